// The marching family, all walking the ray p(z) = (To + z * E.xy / E.z, z) down through the slab
// z in [-s*r, s*(1 - r)] in equal layers. Sample i sits at z_i = zTop - i * dz and uv_i = To + z_i *
// dir, computed from i (never accumulated, so long marches keep their precision); a sample is
// "below" the relief when z_i <= s * (h(uv_i) - r).
//   steep  McGuire & McGuire, Steep Parallax Mapping, I3D 2005 poster: first layer below.
//   pom    Tatarchuk, Dynamic Parallax Occlusion Mapping with Approximate Soft Shadows, I3D 2006:
//          layers n = mix(maxSteps, minSteps, E.z) (her eq. for the sample count), then the ray
//          intersected with the line through the last two height samples.
//   relief Policarpo, Oliveira & Comba, Real-Time Relief Mapping on Arbitrary Polygonal Surfaces,
//          I3D 2005: linear search, then binary search in the bracketing layer.
//   secant Risser, Shah & Pattanaik, Faster Relief Mapping Using the Secant Method, JGT 2007
//          (interval mapping): linear search, then secant steps that keep the root bracketed.
// With TechniqueParams::layersPerPx > 0 the layer count also comes from the pixel's footprint: the
// ray's screen length through the slab times layersPerPx (plabFootprintLayers), never more than the
// angle's count, so the distant and head-on pixels whose ray crosses few pixels take few layers.
// Every loop runs at most PLAB_MAX_STEPS_CAP (+ PLAB_MAX_REFINE_CAP) times.

// Signed distance of ray sample at height z above the relief, fetching one height.
float plabAbove(vec2 uv, float z, TechniqueParams p) {
    return z - p.heightScale * (heightAt(uv) - p.referencePlane);
}

// Linear search shared by all four: n + 1 samples from the slab top to its bottom. Returns the
// bracketing layers [zA, zB] (zA above, dA > 0; zB on or below, dB <= 0) and false when the very
// first sample is already below (no bracket to refine). The last sample sits exactly at the slab
// bottom z = -s*r, where d = -s*r - s*(h - r) <= 0 for any h >= 0 (exact in floating point, as
// rounding is monotonic), so the search always ends below the relief.
bool plabLinearSearch(vec2 To, vec2 dir, float zTop, float dz, int n, TechniqueParams p,
                      PLAB_INOUT(int) steps, PLAB_OUT(float) zA, PLAB_OUT(float) dA,
                      PLAB_OUT(float) zB, PLAB_OUT(float) dB) {
    zA = zTop;
    dA = 1.0f;
    zB = zTop;
    dB = 0.0f;
    float zBottom = -(p.heightScale * p.referencePlane);
    for (int i = 0; i <= PLAB_MAX_STEPS_CAP; ++i) {
        if (i > n) break;
        plabIterationCount += 1;
        float z = (i == n) ? zBottom : zTop - float(i) * dz;
        vec2 uv = To + dir * z;
        float d = plabAbove(uv, z, p);
        steps += 1;
        PLAB_RECORD(uv, z);
        if (d <= 0.0f) {
            zB = z;
            dB = d;
            return i > 0;
        }
        zA = z;
        dA = d;
    }
    zB = zBottom;  // not reached: the loop always returns at i == n
    return false;
}

// The layers the footprint asks for: the screen length, in pixels, of the ray's path over the
// texture from the slab's top to its bottom (s * dir through J^-1), times layersPerPx, rounded up; at
// least 1 and at most n (the angle's count). n where the limit is off or the footprint unknown.
int plabFootprintLayers(int n, vec2 dir, vec4 footprint, TechniqueParams p) {
    if (p.layersPerPx <= 0) return n;
    float len = plabScreenLength(footprint, dir * p.heightScale);
    if (!(len >= 0.0f)) return n;
    float want = ceil(len * float(p.layersPerPx));
    return want >= float(n) ? n : max(int(want), 1);
}

// Common set-up: direction, slab top and layer size, for n layers (the angle's count, which the
// footprint limit may lower). Returns false (uv = To) for a ray that cannot be marched or a flat
// slab (s == 0, where B = To).
bool plabMarchSetup(vec3 E, vec4 footprint, TechniqueParams p, PLAB_INOUT(int) n, PLAB_OUT(vec2) dir,
                    PLAB_OUT(float) zTop, PLAB_OUT(float) dz) {
    dir = vec2(0.0f);
    zTop = 0.0f;
    dz = 0.0f;
    if (!plabEyeUsable(E) || !(p.heightScale > 0.0f)) return false;
    dir = vec2(E.x, E.y) / E.z;
    n = plabFootprintLayers(n, dir, footprint, p);
    zTop = p.heightScale * (1.0f - p.referencePlane);
    dz = p.heightScale / float(n);
    return true;
}

vec2 plabSteep(vec2 To, vec3 E, vec4 footprint, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.maxSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, footprint, p, n, dir, zTop, dz)) return To;
    float zA, dA, zB, dB;
    plabLinearSearch(To, dir, zTop, dz, n, p, steps, zA, dA, zB, dB);
    return To + dir * zB;
}

vec2 plabPom(vec2 To, vec3 E, vec4 footprint, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int lo = plabClampSteps(p.minSteps, PLAB_MAX_STEPS_CAP);
    int hi = plabClampSteps(p.maxSteps, PLAB_MAX_STEPS_CAP);
    // Tatarchuk 2006: more layers at grazing angles. E.z is clamped to [0, 1] for safety.
    int n = plabClampSteps(int(mix(float(max(lo, hi)), float(min(lo, hi)), clamp(E.z, 0.0f, 1.0f)) + 0.5f),
                           PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, footprint, p, n, dir, zTop, dz)) return To;
    float zA, dA, zB, dB;
    if (!plabLinearSearch(To, dir, zTop, dz, n, p, steps, zA, dA, zB, dB) || !(dA > dB))
        return To + dir * zB;
    // Intersect the ray with the segment joining the two height samples: the distance above the
    // relief goes from dA > 0 to dB <= 0 linearly between zA and zB.
    float w = dA / (dA - dB);
    return To + dir * mix(zA, zB, w);
}

// Binary search of the bracket [zA (above), zB (on or below)] with `refine` halvings (at most
// PLAB_MAX_REFINE_CAP: see PLAB_REFINE_LOOP_CAP), one fetch each; the bracket keeps one crossing
// inside. Shared by relief and cone.
void plabBisect(vec2 To, vec2 dir, int refine, TechniqueParams p, PLAB_INOUT(int) steps, PLAB_INOUT(float) zA,
                PLAB_INOUT(float) zB) {
    for (int i = 0; i < PLAB_REFINE_LOOP_CAP; ++i) {
        if (i >= refine) break;
        plabIterationCount += 1;
        float zM = 0.5f * (zA + zB);
        vec2 uv = To + dir * zM;
        float d = plabAbove(uv, zM, p);
        steps += 1;
        PLAB_RECORD(uv, zM);
        if (d <= 0.0f) zB = zM;
        else zA = zM;
    }
}

vec2 plabRelief(vec2 To, vec3 E, vec4 footprint, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.maxSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, footprint, p, n, dir, zTop, dz)) return To;
    float zA, dA, zB, dB;
    if (!plabLinearSearch(To, dir, zTop, dz, n, p, steps, zA, dA, zB, dB) || !(dA > dB))
        return To + dir * zB;
    plabBisect(To, dir, p.refineSteps, p, steps, zA, zB);
    // Policarpo et al. return the last depth found below; the midpoint of the final bracket halves
    // the worst-case error at no extra fetch.
    return To + dir * (0.5f * (zA + zB));
}

vec2 plabSecant(vec2 To, vec3 E, vec4 footprint, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.maxSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, footprint, p, n, dir, zTop, dz)) return To;
    float zA, dA, zB, dB;
    if (!plabLinearSearch(To, dir, zTop, dz, n, p, steps, zA, dA, zB, dB) || !(dA > dB))
        return To + dir * zB;
    for (int i = 0; i < PLAB_REFINE_LOOP_CAP; ++i) {  // at most refineSteps: see PLAB_REFINE_LOOP_CAP
        if (i >= p.refineSteps) break;
        plabIterationCount += 1;
        // Secant (regula falsi) point of the bracket; dA > 0 >= dB so dA - dB > 0.
        float zM = mix(zA, zB, dA / (dA - dB));
        vec2 uv = To + dir * zM;
        float d = plabAbove(uv, zM, p);
        steps += 1;
        PLAB_RECORD(uv, zM);
        if (d <= 0.0f) {
            zB = zM;
            dB = d;
        } else {
            zA = zM;
            dA = d;
        }
        if (zA == zB) break;
    }
    return To + dir * mix(zA, zB, dA / (dA - dB));
}
