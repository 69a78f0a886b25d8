// cone: relaxed cone stepping (Policarpo & Oliveira, "Relaxed Cone Stepping for Relief Mapping",
// GPU Gems 3 ch. 18, 2007) with binary refinement. The cone map (core/cone_map.h) holds one ratio
// c per bilinear patch cell (uv of radius per unit of h), valid for an apex anywhere on the patch,
// so it is fetched without filtering (Ban et al., EGSR 2024: interpolated per-texel cones are not
// valid between texels). With w = c / s (uv per unit of z) and the ray's horizontal speed
// k = |E.xy| / E.z, a ray at height dz above the relief steps down by w * dz / (k + w): the
// descent at which it leaves the cone (GPU Gems 3 eq. in listing 18-6). The relaxed property
// (core/cone_map.h) guarantees a step never leaves a solid it entered, so the first step ending
// below the relief brackets exactly one crossing, the first hit, which binary search refines.
// Positions come from the descent t along the ray (uv = To + dir * (zTop - t)).

#define PLAB_CONE_CONVERGED 1e-5f

// The cone cell (level-0 pyramid layout) holding texel-space x along an axis of n texels.
int plabConeCell(float x, int n, bool repeat) {
    int i = int(floor(x));
    if (repeat) return plabWrapIndex(i, n);  // |i| < 4194304 (plabCone checks)
    return clamp(i, -1, n - 1) + 1;
}

vec2 plabCone(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.coneSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, vec4(0.0f), p, n, dir, zTop, dz) || p.mapWidth < 1 || p.mapHeight < 1) return To;
    float s = p.heightScale;
    bool repeat = p.wrapRepeat != 0;
    float k = length(dir);
    // Patch indices stay exact in float and int only this far out; beyond it the ray is marched
    // from To's own tile (repeat) or answered with To (clamp).
    vec2 tile = repeat ? floor(To) : vec2(0.0f);
    float tPrev = 0.0f;
    float t = 0.0f;
    bool below = false;
    for (int i = 0; i < PLAB_MAX_STEPS_CAP; ++i) {
        if (i >= n) break;
        plabIterationCount += 1;
        float z = zTop - t;
        vec2 uv = To + dir * z;
        float d = plabAbove(uv, z, p);
        vec2 rel = uv - tile;
        float xc = rel.x * float(p.mapWidth) - 0.5f;
        float yc = rel.y * float(p.mapHeight) - 0.5f;
        if (!(abs(xc) < 4194304.0f) || !(abs(yc) < 4194304.0f)) break;
        float c = coneAt(ivec2(plabConeCell(xc, p.mapWidth, repeat), plabConeCell(yc, p.mapHeight, repeat)));
        steps += 1;
        PLAB_RECORD(uv, z);
        if (d <= 0.0f) {
            below = true;
            break;
        }
        // Cone steps approach a surface they do not cross geometrically (each leaves a fixed
        // fraction of d): within PLAB_CONE_CONVERGED * s of it the ray has arrived. (A ray that
        // only grazes an edge that closely stops there too: a near miss, counted by the tests.)
        if (d <= PLAB_CONE_CONVERGED * s) return uv;
        float w = c / s;
        tPrev = t;
        // k + w > 0 unless c == 0 and the view is head-on; then the cone allows no step.
        float step = (k + w) > 0.0f ? w * d / (k + w) : 0.0f;
        t = min(t + step, s);
    }
    if (!below) return To + dir * (zTop - t);  // cap reached: the last point known above
    if (t == 0.0f) return To + dir * zTop;  // the slab top is already on the relief
    // Binary search in [tPrev (above), t (on or below)]: one crossing inside by the relaxed cone.
    float zA = zTop - tPrev;
    float zB = zTop - t;
    plabBisect(To, dir, p.refineSteps, p, steps, zA, zB);
    return To + dir * (0.5f * (zA + zB));
}
