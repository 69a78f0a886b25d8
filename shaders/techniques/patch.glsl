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
// With C > 0 (the segment starts above the relief), the stable pair of roots (Numerical Recipes
// 5.6: q = -(B + sign(B) sqrt(D)) / 2, roots C/q and q/A, neither cancelling) holds the first
// crossing in one of them, known from B's sign alone: for B < 0, q > 0 and C/q is the smaller root
// when A > 0 (both positive) and the only positive one when A < 0 (their product C/A is negative);
// for B >= 0 a positive root needs A < 0, and it is q/A. So one division, no branch: code that runs
// in every pass of maxmip and distance on llvmpipe, needed or not (techniques/common.glsl,
// PLAB_REFINE_LOOP_CAP). That root is the answer where the end is at or below the relief (q(1) <= 0:
// exactly one root in (0, 1], clamped there against rounding), or, with both ends above, where a
// convex q dips below 0 inside (A > 0, B < 0, its vertex -B / 2A inside, D >= 0).
float plabPatchFirstRoot(float A, float B, float C) {
    float q1 = C + B + A;
    float disc = B * B - 4.0f * A * C;
    float sq = sqrt(max(0.0f, disc));
    bool falling = B < 0.0f;
    float q = -0.5f * (B + (falling ? -sq : sq));
    // q > 0 when falling; A == 0 with B >= 0 is never a hit. A zero divisor (that, or a q flushed
    // to zero by denormal inputs) divides by 1 instead: no division by zero, whatever the inputs.
    float den = falling ? q : A;
    float root = (falling ? C : q) / (den != 0.0f ? den : 1.0f);
    bool hit = q1 <= 0.0f || (A > 0.0f && falling && -B < 2.0f * A && disc >= 0.0f);
    return C <= 0.0f ? 0.0f : (hit ? clamp(root, 0.0f, 1.0f) : -1.0f);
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
    float hIn = h00 + c1 * aIn + (c2 + c3 * aIn) * bIn;  // the bilinear height at the entry
    float C = (z0 - t) - s * (hIn - r);
    float B = -dt - s * ((c1 + c3 * bIn) * da + (c2 + c3 * aIn) * db);
    float A = -s * c3 * da * db;
    float sigma = plabPatchFirstRoot(A, B, C);
    if (sigma < 0.0f && tOut >= s) sigma = 1.0f;
    return sigma;
}
