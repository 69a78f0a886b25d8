// distance: sphere tracing through a 3D distance volume (Donnelly, "Per-Pixel Displacement Mapping
// with Distance Functions", GPU Gems 2 ch. 8, 2005), and near the relief the exact test of each
// bilinear patch the ray crosses (the patch quadratic maxmip uses, techniques/patch.glsl), so it
// never steps past the first hit: a conservative technique (core/technique_table.h).
// The volume (core/distance_volume.h) is at the map's xy resolution and holds the distance to a
// slightly dilated solid; its trilinear value less a voxel's half diagonal hd (at the built scale,
// from distanceVoxel) is a lower bound on the distance to the solid below the relief anywhere, in
// uv units for the height scale it was built for. For another height scale s it is rescaled by
// min(1, s / sBuilt), still a lower bound (the z axis is stretched by s / sBuilt). Includer
// supplies float distanceAt(vec3 uvw), w = the height level (z / s + r) in [0, 1], and
// patchCornersAt (techniques/patch.glsl).
//
// Why a march near the relief is not enough. Until 2026-12 this technique marched fixed steps of
// hd / 2 (path length) near the relief and bisected the first bracket: a ray that clips a sliver
// of solid shorter than a step (the rim of a pit, a thin wall's top, a pillar's corner) stepped
// over it and hit the relief behind it, up to a pit's width later (issue 23: 0.1-10% of pixels
// overshooting by up to 68 texels on real texture sets). The bound cannot take the ray closer than
// about hd to the relief either (Donnelly's stall: it is up to hd short of the true distance).
//
// The walk, at most distanceSteps + refineSteps fetches in all:
// - Sphere step: where the bound d (path length) exceeds `band` (hd / 4 at this s), the ray
//   advances by d, which never passes the relief. (Measured side by side, time / flat over five
//   maps at 128x128, default settings: band hd / 10 6.62, hd / 4 6.84 but converging (p99
//   2.2e-5 at 128 steps, 10.7 with hd / 10), hd / 2 7.23, hd 7.96, 2 hd 9.24; 0: 6.69 and a
//   Zeno stall, p99 49 at 128 steps.)
// - Patch test: closer, the ray is in the band. It tests the bilinear patch it is in exactly over
//   the stretch of the ray inside it (one gather of the four corners) and returns the first root
//   there if there is one; else it moves into the next patch along the ray. Patch indices only
//   move forward, one patch per test, so rounding cannot undo progress.
// - Leaving the band: after a patch with no hit, when the ray leaves it higher above the patch's
//   highest corner than hd + band (the bound, about hd short of the distance, which is at most
//   that height, could then allow a sphere step), the volume is asked again.
// Every point of the ray above the descent t it has reached lies above the relief (sphere steps
// by the bound, patches by their exact test), so when the fetches run out the answer is that
// point: short of B, never past it. refineSteps = 0: sphere tracing only, no patch test (the
// trace stops where the bound reaches 0, above the relief).
// Float patch indices: as maxmip, a ray crossing more than PLAB_MAXMIP_MAX_PATCHES patches (or
// starting that far out under clamp) is only sphere-traced.
// Every loop has a hard cap: PLAB_MAX_STEPS_CAP + PLAB_MAX_REFINE_CAP passes (each pass of the
// outer loop makes at least one fetch, so the fetch budget ends it first);
// steps <= distanceSteps + refineSteps.

// GL filters with sub-texel weights of limited precision (the spec leaves the bits to the
// implementation; Vulkan's least subTexelPrecisionBits is 4). A weight off by 2^-4 along an axis
// moves a lerp of two voxels at most 2^-4 of their difference, which G's 1-Lipschitz values keep
// within that axis's voxel extent: the bound subtracts (ex + ey + ez) / 16 beyond hd, so that it
// holds on any conforming filter, not only on an exact one.
#define PLAB_DISTANCE_WEIGHT_ERROR (1.0f / 16.0f)

vec2 plabDistance(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    int n = plabClampSteps(p.distanceSteps, PLAB_MAX_STEPS_CAP);
    vec2 dir;
    float zTop, dz;
    if (!plabMarchSetup(E, vec4(0.0f), p, n, dir, zTop, dz) || !(p.distanceScale > 0.0f)) return To;
    float s = p.heightScale;
    float r = p.referencePlane;
    float scale = min(1.0f, s / p.distanceScale);
    vec3 v = p.distanceVoxel;
    float vzBuilt = v.z * p.distanceScale;
    float offset = 0.5f * sqrt(v.x * v.x + v.y * v.y + vzBuilt * vzBuilt) +
                   PLAB_DISTANCE_WEIGHT_ERROR * (v.x + v.y + vzBuilt);  // at the built scale
    float halfDiag = 0.5f * sqrt(v.x * v.x + v.y * v.y + (v.z * s) * (v.z * s));  // hd at this s
    float band = 0.25f * halfDiag;  // path length; below it, patch tests
    int refine = min(max(p.refineSteps, 0), PLAB_MAX_REFINE_CAP);
    int budget = n + refine;

    // Texel space, as maxmip (techniques/patch.glsl).
    int W = p.mapWidth;
    int H = p.mapHeight;
    bool repeat = p.wrapRepeat != 0;
    vec2 tile = repeat ? floor(To) : vec2(0.0f);
    float gx = -dir.x * float(W);  // patches per unit of descent t
    float gy = -dir.y * float(H);
    float x0 = (To.x - tile.x) * float(W) - 0.5f - zTop * gx;
    float y0 = (To.y - tile.y) * float(H) - 0.5f - zTop * gy;
    bool patches = refine > 0 && W > 0 && H > 0 && abs(gx) * s < PLAB_MAXMIP_MAX_PATCHES &&
                   abs(gy) * s < PLAB_MAXMIP_MAX_PATCHES && abs(x0) < PLAB_MAXMIP_MAX_PATCHES &&
                   abs(y0) < PLAB_MAXMIP_MAX_PATCHES;
    float invGx = gx != 0.0f ? 1.0f / gx : 0.0f;
    float invGy = gy != 0.0f ? 1.0f / gy : 0.0f;

    float t = 0.0f;  // descent below the slab top: the ray above it is above the relief
    int px = 0;
    int py = 0;
    bool walked = false;
    int used = 0;
    // Two inner loops, sphere steps and patch tests, rather than one loop with a branch: a SIMD
    // machine runs both sides of a branch for the whole group, but a loop only while some lane is
    // in it (llvmpipe: its body at least once), so a lane in one phase does not pay for the other's
    // work on every step (as in maxmip).
    int cap = PLAB_MAX_STEPS_CAP + PLAB_MAX_REFINE_CAP;
    for (int pass = 0; pass < cap; ++pass) {
        if (used >= budget || t >= s) break;
        // Sphere steps while the bound allows more than a band's length.
        bool near = false;
        for (int i = 0; i < cap; ++i) {
            if (used >= budget || t >= s) break;
            plabIterationCount += 1;
            float z = zTop - t;
            vec2 uv = To + dir * z;
            float d = (distanceAt(vec3(uv.x, uv.y, z / s + r)) - offset) * scale;
            used += 1;
            steps += 1;
            PLAB_RECORD(uv, z);
            if (d > band || (!patches && d > 0.0f)) {
                t = min(t + d * E.z, s);  // path length d descends by d * E.z
                continue;
            }
            near = true;
            break;
        }
        if (!near || !patches) break;  // the fetches ran out, or sphere tracing only reached 0
        // The patch holding the ray at t; never behind the one the walk last left.
        int nx = plabDirFloor(x0 + gx * t, gx);
        int ny = plabDirFloor(y0 + gy * t, gy);
        if (walked) {
            nx = gx > 0.0f ? max(nx, px) : (gx < 0.0f ? min(nx, px) : px);
            ny = gy > 0.0f ? max(ny, py) : (gy < 0.0f ? min(ny, py) : py);
        }
        px = nx;
        py = ny;
        walked = true;
        // Exact tests of the patches the ray crosses, until a hit or the ray leaves the band.
        for (int i = 0; i < cap; ++i) {
            if (used >= budget || t >= s) break;
            plabIterationCount += 1;
            int cx = plabMaxmipCell(px, W, repeat);
            int cy = plabMaxmipCell(py, H, repeat);
            // Clamp's outer strips have no far edge: the ray stays in them.
            bool openX = gx == 0.0f || (!repeat && (gx > 0.0f ? cx == W : cx == 0));
            bool openY = gy == 0.0f || (!repeat && (gy > 0.0f ? cy == H : cy == 0));
            float tx = openX ? 3.0e38f : (float(gx > 0.0f ? px + 1 : px) - x0) * invGx;
            float ty = openY ? 3.0e38f : (float(gy > 0.0f ? py + 1 : py) - y0) * invGy;
            float tOut = min(max(min(tx, ty), t), s);
            vec4 corners = patchCornersAt(ivec2(cx, cy), repeat);
            used += 1;
            steps += 1;
            PLAB_RECORD(To + dir * (zTop - t), zTop - t);
            float sigma = plabPatchHit(corners, x0, y0, gx, gy, t, tOut, px, py, cx, cy, W, H, repeat, zTop, s, r);
            if (sigma >= 0.0f) return To + dir * (zTop - min(t + sigma * (tOut - t), s));
            if (tx <= ty) px += gx > 0.0f ? 1 : -1;
            if (ty <= tx) py += gy > 0.0f ? 1 : -1;
            t = tOut;
            float highest = max(max(corners.x, corners.y), max(corners.z, corners.w));
            if ((zTop - t) - s * (highest - r) > offset * scale + band) break;  // ask the volume again
        }
    }
    return To + dir * (zTop - t);
}
