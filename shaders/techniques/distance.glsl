// distance: sphere tracing through a 3D distance volume (Donnelly, "Per-Pixel Displacement Mapping
// with Distance Functions", GPU Gems 2 ch. 8, 2005), then a march and a bisection near the relief.
// The volume (core/distance_volume.h) is at the map's xy resolution and holds the distance to a
// slightly dilated solid; its trilinear value less a voxel's half diagonal hd (at the built scale,
// from distanceVoxel) is a lower bound on the distance to the solid below the relief anywhere, in
// uv units for the height scale it was built for. For another height scale s it is rescaled by
// min(1, s / sBuilt), still a lower bound (the z axis is stretched by s / sBuilt). Includer
// supplies float distanceAt(vec3 uvw), w = the height level (z / s + r) in [0, 1].
//
// 1. Trace, at most distanceSteps fetches. Where the bound d exceeds a march step (hd / 2 at this
//    s) the ray advances by d: a sphere step, which never passes the relief. Closer (the bound is
//    up to hd short of the true distance, so sphere steps there would shrink geometrically:
//    Donnelly's stall) the ray is in the band: it fetches the height where it is, once on entering
//    (which also finds a ray that touches the relief at To), then advances by march steps with a
//    height fetch at each end, as POM's layers do. While the height above the relief stays below
//    hd + a march step no volume fetch is made (the bound, typically about hd short of the
//    distance, which is at most that height, seldom allows a longer step there); above that the
//    volume is asked again before each march step. The trace ends at the first sample on
//    or below the relief.
// 2. Refine, with refineSteps fetches plus the trace's unused ones: the march goes on if the trace
//    found no sample below; once one is, bisection of [last above, first below] down to a 48th of
//    a march step, and the answer is the last bracket intersected linearly as in POM (its midpoint
//    if the height above the relief at its upper end was never fetched). refineSteps = 0: sphere
//    tracing only, no height fetch (what tests/core/safe_techniques_test.cpp checks never passes
//    the first hit); march steps, like POM's layers, can step over a feature thinner than a step.
// Every loop has a hard cap: PLAB_MAX_STEPS_CAP passes for the trace, PLAB_MAX_STEPS_CAP +
// PLAB_MAX_REFINE_CAP for the refinement; steps <= distanceSteps + refineSteps.

vec2 plabDistance(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.distanceSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, p, n, dir, zTop, dz) || !(p.distanceScale > 0.0f)) return To;
    float s = p.heightScale;
    float scale = min(1.0f, s / p.distanceScale);
    vec3 v = p.distanceVoxel;
    float vzBuilt = v.z * p.distanceScale;
    float offset = 0.5f * sqrt(v.x * v.x + v.y * v.y + vzBuilt * vzBuilt);  // hd at the built scale
    float halfDiag = 0.5f * sqrt(v.x * v.x + v.y * v.y + (v.z * s) * (v.z * s));  // hd at this s
    float march = 0.5f * halfDiag;              // a march step, path length; below it, the band
    float stepT = max(march * E.z, 1e-7f * s);  // its descent
    int refine = min(max(p.refineSteps, 0), PLAB_MAX_REFINE_CAP);
    bool marches = refine > 0;

    float tA = 0.0f;   // descent below the slab top of the last point known above the relief
    float gA = -1.0f;  // its height above the relief, where fetched (else < 0)
    float tB = s;      // the first sample on or below it, once found
    float gB = 0.0f;
    bool bracketed = false;
    bool near = false;  // in the march band: skip the volume while the height above stays small
    int used = 0;
    // 1. Trace.
    for (int i = 0; i < PLAB_MAX_STEPS_CAP; ++i) {
        if (used >= n || tA >= s) break;
        plabIterationCount += 1;
        if (!near || gA > offset * scale + march) {
            float z = zTop - tA;
            vec2 uv = To + dir * z;
            float d = (distanceAt(vec3(uv.x, uv.y, z / s + p.referencePlane)) - offset) * scale;
            used += 1;
            steps += 1;
            PLAB_RECORD(uv, z);
            if (!marches) {
                if (!(d > 0.0f)) break;
                tA = min(tA + d * E.z, s);  // path length d descends by d * E.z
                continue;
            }
            if (d > march) {
                tA = min(tA + d * E.z, s);
                gA = -1.0f;
                near = false;
                continue;
            }
            near = true;
            if (used >= n) break;
            if (!(gA > 0.0f)) {
                // Entering the band from a sphere step (or the slab top, where the ray may touch the
                // relief at To itself): the height above it here, for the bracket's upper end.
                float g0 = plabAbove(uv, z, p);
                used += 1;
                steps += 1;
                PLAB_RECORD(uv, z);
                if (g0 <= 0.0f) {
                    tB = tA;
                    gB = g0;
                    bracketed = true;
                    break;
                }
                gA = g0;
                if (used >= n) break;
            }
        }
        float tI = min(tA + stepT, s);
        float zI = zTop - tI;
        vec2 uvI = To + dir * zI;
        float g = plabAbove(uvI, zI, p);
        used += 1;
        steps += 1;
        PLAB_RECORD(uvI, zI);
        if (g <= 0.0f) {
            tB = tI;
            gB = g;
            bracketed = true;
            break;
        }
        tA = tI;
        gA = g;
    }
    if (!marches || tA >= s) return To + dir * (zTop - tA);
    // 2. Refine: march on until a sample is below, then bisect.
    int budget = refine + (n - used);
    for (int i = 0; i < PLAB_MAX_STEPS_CAP + PLAB_MAX_REFINE_CAP; ++i) {
        if (i >= budget) break;
        // Down to a 48th of a march step (6 halvings of a full one; not a power of two, so that
        // rounding cannot flip the count between GPU and twin).
        if (bracketed && !(tB - tA > stepT * (1.0f / 48.0f))) break;
        plabIterationCount += 1;
        float tI = bracketed ? 0.5f * (tA + tB) : min(tA + stepT, s);
        if (bracketed && !(tI > tA && tI < tB)) break;  // the bracket is down to float spacing
        float zI = zTop - tI;
        vec2 uv = To + dir * zI;
        float g = plabAbove(uv, zI, p);
        steps += 1;
        PLAB_RECORD(uv, zI);
        if (g <= 0.0f) {
            tB = tI;
            gB = g;
            bracketed = true;
        } else {
            tA = tI;
            gA = g;
        }
    }
    if (!bracketed) return To + dir * (zTop - tA);
    if (!(gA > 0.0f)) return To + dir * (zTop - 0.5f * (tA + tB));  // the upper end's height never fetched
    return To + dir * (zTop - mix(tA, tB, gA / (gA - gB)));
}
