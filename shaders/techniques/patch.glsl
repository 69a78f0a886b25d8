// The exact ray / bilinear-patch test that maxmip and distance share: in texel space x = u*W - 1/2
// (relative to To's tile under repeat, absolute under clamp), the ray is at x0 + gx*t, y0 + gy*t
// at descent t below the slab top z0, and patch (px, py) is the square between texel centres
// px, px + 1 and py, py + 1, whose level-0 cell (core/max_pyramid.h) is plabMaxmipCell.

// Rays that cross more patches than this along an axis (or start that far out under clamp) are
// beyond float's exact patch indices: they report the cap as reached.
#define PLAB_MAXMIP_MAX_PATCHES 4194304.0f

// The patch index holding x for a ray moving with sign(g): at a boundary the ray is in the patch it
// moves into.
int plabDirFloor(float x, float g) { return g >= 0.0f ? int(floor(x)) : int(ceil(x)) - 1; }

// Level-0 cell of relative patch index pIdx along an axis of n texels.
int plabMaxmipCell(int pIdx, int n, bool repeat) {
    if (repeat) return plabWrapIndex(pIdx, n);
    return clamp(pIdx, -1, n - 1) + 1;
}

// First sigma in [0, 1] with q(sigma) = C + B*sigma + A*sigma^2 <= 0, or -1 (the patch quadratic
// of Ramsey, Potter & Hansen, JGT 2004, as in core/exact_hit.cpp, in float).
float plabPatchFirstRoot(float A, float B, float C) {
    if (C <= 0.0f) return 0.0f;
    float q1 = C + B + A;
    // One square root and one stable pair of roots for every case (Numerical Recipes 5.6: q = -(B +
    // sign(B) sqrt(D)) / 2, roots q/A and C/q): code that runs in every pass on llvmpipe, needed or
    // not (techniques/common.glsl, PLAB_REFINE_LOOP_CAP), so it is written once.
    float disc = B * B - 4.0f * A * C;
    float sq = sqrt(max(0.0f, disc));
    float q = -0.5f * (B + (B >= 0.0f ? sq : -sq));
    float r1 = q != 0.0f ? C / q : 2.0f;
    if (q1 > 0.0f) {
        // Both ends above: a crossing needs a convex q dipping below 0 inside (0, 1); then B < 0 and
        // the first root is C/q = 2C / (-B + sqrt(D)).
        if (A <= 0.0f || B >= 0.0f || -B >= 2.0f * A || disc < 0.0f) return -1.0f;
        return clamp(r1, 0.0f, 1.0f);
    }
    // The end is below, so B < 0 here; a line (A == 0) crosses at -C/B, which C/q is (q = -B).
    if (A == 0.0f) return clamp(r1, 0.0f, 1.0f);
    float best = 2.0f;
    float r0 = q / A;
    if (r0 >= -1e-6f && r0 <= 1.0f + 1e-6f) best = min(best, r0);
    if (r1 >= -1e-6f && r1 <= 1.0f + 1e-6f) best = min(best, r1);
    if (best <= 1.0f + 1e-6f) return clamp(best, 0.0f, 1.0f);
    // Rounding put both roots outside: bisect the bracket q(0) > 0 >= q(1) until it is under
    // float's resolution of sigma near 1 (2^-24: 24 halvings). The loop stops on the bracket,
    // under a hard cap of 64, and not after a constant 32 halvings: a compiler unrolls a
    // constant count that small, and llvmpipe then runs every unrolled halving in every pass
    // of maxmip and distance (it does not branch around code that no lane needs).
    float lo = 0.0f, hi = 1.0f;
    for (int k = 0; k < 64; ++k) {
        if (!(hi - lo > 5.9604645e-8f)) break;
        plabIterationCount += 1;
        float mid = 0.5f * (lo + hi);
        if (C + mid * (B + mid * A) > 0.0f) lo = mid;
        else hi = mid;
    }
    return hi;
}

// First sigma in [0, 1] at which the ray, over descents [t, tOut] inside patch (px, py) (cell cx,
// cy, four corners from patchCornersAt), meets the relief z = s*(h - r); -1 when it stays above.
// Along the segment the bilinear height is quadratic in sigma, so the gap ray - relief is
// q(sigma) = C + B*sigma + A*sigma^2. Clamp's outer strips (cell 0 or W along an axis) are
// constant along that axis. The slab bottom is never above the relief (h >= 0): a segment that
// ends there hits at its end.
float plabPatchHit(vec4 corners, float x0, float y0, float gx, float gy, float t, float tOut, int px, int py,
                   int cx, int cy, int W, int H, bool repeat, float z0, float s, float r) {
    bool boundedX = repeat || (cx != 0 && cx != W);
    bool boundedY = repeat || (cy != 0 && cy != H);
    float h00 = corners.w;
    float h10 = corners.z;
    float h01 = corners.x;
    float h11 = corners.y;
    float aIn = boundedX ? clamp(x0 + gx * t - float(px), 0.0f, 1.0f) : 0.0f;
    float bIn = boundedY ? clamp(y0 + gy * t - float(py), 0.0f, 1.0f) : 0.0f;
    float da = boundedX ? clamp(x0 + gx * tOut - float(px), 0.0f, 1.0f) - aIn : 0.0f;
    float db = boundedY ? clamp(y0 + gy * tOut - float(py), 0.0f, 1.0f) - bIn : 0.0f;
    float dt = tOut - t;
    float c1 = h10 - h00;
    float c2 = h01 - h00;
    float c3 = (h00 - h10) - (h01 - h11);
    float hIn = mix(mix(h00, h10, aIn), mix(h01, h11, aIn), bIn);
    float C = (z0 - t) - s * (hIn - r);
    float B = -dt - s * ((c1 + c3 * bIn) * da + (c2 + c3 * aIn) * db);
    float A = -s * c3 * da * db;
    float sigma = plabPatchFirstRoot(A, B, C);
    if (sigma < 0.0f && tOut >= s) sigma = 1.0f;
    return sigma;
}
