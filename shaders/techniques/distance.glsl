// distance: sphere tracing through a 3D distance volume (Donnelly, "Per-Pixel Displacement Mapping
// with Distance Functions", GPU Gems 2 ch. 8, 2005). The volume (core/distance_volume.h) holds at
// each voxel a lower bound on the distance to the solid below the relief, in uv units for the
// height scale it was built for, less the voxel's half diagonal, so that its trilinear
// interpolation is itself a lower bound anywhere (the distance is 1-Lipschitz). For another height
// scale s it is rescaled by min(1, s / sBuilt), still a lower bound (the z axis is stretched by
// s / sBuilt). Sphere tracing therefore never passes through the relief; it stalls within about a
// voxel of it, and a short linear march (refineSteps height fetches of half a voxel diagonal each,
// the last segment intersected as in POM) finishes. Includer supplies float distanceAt(vec3 uvw),
// w = the height level (z / s + r) in [0, 1].

vec2 plabDistance(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.distanceSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, p, n, dir, zTop, dz) || !(p.distanceScale > 0.0f)) return To;
    float s = p.heightScale;
    float scale = min(1.0f, s / p.distanceScale);
    float t = 0.0f;  // descent below the slab top
    for (int i = 0; i < PLAB_MAX_STEPS_CAP; ++i) {
        if (i >= n) break;
        plabIterationCount += 1;
        float z = zTop - t;
        vec2 uv = To + dir * z;
        float d = distanceAt(vec3(uv.x, uv.y, z / s + p.referencePlane)) * scale;
        steps += 1;
        PLAB_RECORD(uv, z);
        if (!(d > 0.0f)) break;
        // Path length d along the unit ray descends by d * E.z.
        t = min(t + d * E.z, s);
        if (t >= s) break;
    }
    // Final march from the traced point: half a voxel diagonal (scaled to this s) per fetch.
    vec3 v = p.distanceVoxel;
    float halfDiag = 0.5f * sqrt(v.x * v.x + v.y * v.y + (v.z * s) * (v.z * s));
    float stepT = max(halfDiag * E.z, 1e-7f * s);
    int refine = min(max(p.refineSteps, 0), PLAB_MAX_REFINE_CAP);
    float zA = zTop - t;
    float dA = 1.0f;
    for (int i = 0; i < PLAB_MAX_REFINE_CAP; ++i) {
        if (i >= refine) break;
        plabIterationCount += 1;
        float tI = min(t + float(i) * stepT, s);
        float zI = zTop - tI;
        vec2 uv = To + dir * zI;
        float d = plabAbove(uv, zI, p);
        steps += 1;
        PLAB_RECORD(uv, zI);
        if (d <= 0.0f) {
            if (i == 0 || !(dA > d)) return uv;
            return To + dir * mix(zA, zI, dA / (dA - d));
        }
        zA = zI;
        dA = d;
        if (tI >= s) break;
    }
    return To + dir * zA;
}
