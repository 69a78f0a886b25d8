// The exact hit B (docs/design.md "Units and spaces"): max-height pyramid, patch walk in crossing
// counts relative to the ray's first patch, and the per-patch quadratic. Double precision, CPU
// only; the GPU techniques are measured against it, it never runs in a shader.
//
// [SECTION] Axis helpers: patch boxes of the pyramid along one axis (repeat / clamp)
// [SECTION] Ray axis: crossing times and crossing counts (the DDA)
// [SECTION] Patch quadratic (Ramsey, Potter & Hansen 2004)
// [SECTION] Construction (the pyramid is core/max_pyramid.h, shared and cached)
// [SECTION] Traversal
#include "core/exact_hit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/limits.h"

namespace plab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Box bound meaning "no edge on this side" (clamp's outer strips).
constexpr int64_t kUnbounded = std::numeric_limits<int64_t>::max();
// Patch crossings along one axis beyond which counts and indices stop being exact in double.
constexpr double kMaxCrossings = 4503599627370496.0;  // 2^52
// Clamp's tile origin is saturated here: far outside the map every index clamps the same way, and
// base + relative index (|relative| <= 2^53) cannot overflow int64.
constexpr double kMaxBase = 1152921504606846976.0;  // 2^60

int64_t floorMod(int64_t i, int64_t n) {
    const int64_t m = i % n;
    return m < 0 ? m + n : m;
}

// [SECTION] Axis helpers -------------------------------------------------------------------------
// Patch p (relative to the tile the ray starts in) spans texel-space x in [p, p + 1), x = u*W - .5,
// between texel centres p and p + 1. `cell` is its level-0 pyramid column.
struct AxisGrid {
    int64_t size = 1;   // texels along the axis
    int64_t cells = 1;  // level-0 cells: size (repeat) or size + 1 (clamp)
    bool repeat = true;
    int64_t base = 0;   // clamp only: absolute patch index of the relative patch 0 (saturated)

    int64_t cell(int64_t p) const {
        if (repeat) return floorMod(p, size);
        return std::clamp(base + p, int64_t(-1), size - 1) + 1;
    }
    // Relative patch range [lo, hi] (kUnbounded / -kUnbounded for none) of the level-`level`
    // node holding patch p whose level-0 cell is c.
    void box(int64_t p, int64_t c, int level, int64_t& lo, int64_t& hi) const {
        const int64_t loC = (c >> level) << level;
        const int64_t hiC = std::min(loC + (int64_t(1) << level), cells) - 1;
        if (repeat) {
            lo = p - c + loC;
            hi = p - c + hiC;
        } else {
            lo = loC == 0 ? -kUnbounded : loC - 1 - base;
            hi = hiC == size ? kUnbounded : hiC - 1 - base;
        }
    }
    // The two texel indices (columns or rows) at the patch's corners.
    void corners(int64_t c, int64_t& i0, int64_t& i1) const {
        cellCorners(c, size, repeat ? Wrap::Repeat : Wrap::Clamp, i0, i1);
    }
    // Under clamp the outer cells are unbounded strips along which h is constant (i0 == i1).
    bool bounded(int64_t c) const { return repeat || (c != 0 && c != size); }
};

// [SECTION] Ray axis ------------------------------------------------------------------------------
// The ray along one axis in patch units, X(t) = o + g*t relative to its first patch p0, with
// t = z0 - z the descent below the slab top z0 = s*(1 - r). The walk never accumulates positions:
// it counts the crossings n of patch boundaries, and the k-th crossing's t comes straight from k
// (Amanatides & Woo 1987, "A fast voxel traversal algorithm", evaluated from k rather than summed,
// so that millions of steps add no drift; crossT is monotone in k, which keeps the order of x and
// y crossings consistent).
struct RayAxis {
    double o = 0.0;   // position in the first patch, [0, 1)
    double g = 0.0;   // patches per unit of t (signed)
    int64_t p0 = 0;   // first patch, relative to the tile origin

    double crossT(int64_t k) const {
        if (g > 0) return (double(k) - o) / g;
        if (g < 0) return ((double(k) - 1.0) + o) / -g;
        return kInf;
    }
    int64_t patch(int64_t n) const { return g > 0 ? p0 + n : (g < 0 ? p0 - n : p0); }
    // Crossings made at or before t (>= atLeast, the count at an earlier t).
    int64_t count(double t, int64_t atLeast) const {
        if (g == 0) return atLeast;
        const double guess = g > 0 ? o + g * t : (1.0 - o) - g * t;
        int64_t n = guess > double(atLeast) ? int64_t(guess) : atLeast;
        while (n > atLeast && crossT(n) > t) --n;
        while (crossT(n + 1) <= t) ++n;
        return n;
    }
    // t at which the ray leaves the relative patch range [lo, hi] it is in; +inf if never.
    double exitT(int64_t lo, int64_t hi) const {
        if (g > 0) return hi == kUnbounded ? kInf : crossT(hi + 1 - p0);
        if (g < 0) return lo == -kUnbounded ? kInf : crossT(p0 - lo + 1);
        return kInf;
    }
    // Position within the patch reached after n crossings, at time t, in [0, 1].
    double local(int64_t n, double t) const {
        const double a = g > 0 ? (g * t - double(n)) + o : (g < 0 ? (g * t + double(n)) + o : o);
        return std::clamp(a, 0.0, 1.0);
    }
};

// [SECTION] Patch quadratic -----------------------------------------------------------------------
// Along the ray through one patch, parametrised by sigma in [0, 1] over the patch's t-interval,
// the local coordinates a, b are linear in sigma, so the bilinear h(a, b) is quadratic in sigma
// and so is q(sigma) = z_ray - s*(h - r) = C + B*sigma + A*sigma^2 (Ramsey, Potter & Hansen,
// "Ray bilinear patch intersections", JGT 9(3), 2004, reduce the 3D ray/patch problem to this
// kind of quadratic; here the ray is already parametrised by height, so it falls out directly).
// q > 0 means the ray is above the relief. Returns the first sigma in [0, 1] with q <= 0, or -1.
double firstRoot(double A, double B, double C) {
    if (C <= 0) return 0.0;  // the ray enters the patch touching or below the relief
    const double q1 = C + B + A;
    if (q1 <= 0) {
        // Exactly one crossing in (0, 1]. The numerically stable pair of roots (Press et al.,
        // Numerical Recipes 5.6): q = -(B + sign(B) sqrt(D)) / 2, roots q/A and C/q; C/q stays
        // accurate as A -> 0, where it tends to the linear root -C/B.
        if (A == 0) return std::clamp(-C / B, 0.0, 1.0);  // B <= -C < 0 here
        const double sq = std::sqrt(std::max(0.0, B * B - 4.0 * A * C));
        const double q = -0.5 * (B + std::copysign(sq, B));
        double best = kInf;
        for (const double root : {q / A, C / q})
            if (root >= -1e-12 && root <= 1.0 + 1e-12) best = std::min(best, root);
        if (best != kInf) return std::clamp(best, 0.0, 1.0);
        // Rounding put both roots outside: bisect the bracket q(0) > 0 >= q(1).
        double lo = 0.0, hi = 1.0;
        for (int k = 0; k < 64 && lo < hi; ++k) {
            const double mid = 0.5 * (lo + hi);
            if (C + mid * (B + mid * A) > 0) lo = mid; else hi = mid;
        }
        return hi;
    }
    // Both ends above: a crossing needs a convex q dipping to <= 0 at a vertex inside (0, 1); the
    // first crossing is then the smaller root, written without cancellation as 2C / (-B + sqrt D)
    // (B < 0 since the vertex -B / 2A is positive).
    if (A <= 0 || B >= 0 || -B >= 2.0 * A) return -1.0;
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0) return -1.0;
    return std::clamp(2.0 * C / (-B + std::sqrt(disc)), 0.0, 1.0);
}

}  // namespace

// [SECTION] Construction ------------------------------------------------------------------------
ExactHitSolver::ExactHitSolver(const HeightMap& map, Wrap wrap) : mMap(&map), mWrap(wrap) {
    if (map.empty()) throw std::invalid_argument("ExactHitSolver: empty height map");
    mPyramid = cachedMaxPyramid(map, wrap);
}

// [SECTION] Traversal ----------------------------------------------------------------------------
// Maximum-mipmap traversal (Tevs, Ihrke & Seidel, "Maximum mipmaps for fast, accurate, and
// scalable dynamic height field rendering", I3D 2008): at level L >= 1 the node holding the
// current patch is skipped whole when the ray's lowest point in it (its exit, z falls along the
// ray) is above s*(max - r), and the walk then tries the next coarser level; otherwise it descends.
// Level 0 is the exact patch test. Nodes are found from wrapped (repeat) or clamped indices while
// the walk keeps unwrapped relative int64 patch indices.
ExactHit ExactHitSolver::intersect(glm::dvec2 To, glm::dvec3 eyeTS, double heightScale,
                                   double referencePlane, const ExactHitOptions& options) const {
    ExactHit out;
    if (!std::isfinite(To.x) || !std::isfinite(To.y) || !std::isfinite(heightScale) ||
        !std::isfinite(referencePlane))
        return out;
    const double eMax = std::max({std::abs(eyeTS.x), std::abs(eyeTS.y), std::abs(eyeTS.z)});
    if (!(eMax > 0) || !std::isfinite(eMax)) return out;
    glm::dvec3 E = eyeTS / eMax;  // scaled first so that the length cannot overflow
    E /= std::sqrt(E.x * E.x + E.y * E.y + E.z * E.z);
    if (!(E.z > 0)) return out;

    const double s = kHeightScaleRange.clamp(heightScale, 0.0);
    const double r = kReferencePlaneRange.clamp(referencePlane, 0.0);
    if (s == 0) {
        out.status = ExactStatus::Hit;
        out.uv = To;
        out.z = 0.0;
        return out;
    }

    const HeightMap& map = *mMap;
    const int64_t W = map.width(), H = map.height();
    const bool repeat = mWrap == Wrap::Repeat;
    const double dx = E.x / E.z, dy = E.y / E.z;  // uv per unit of z along the ray
    RayAxis X, Y;
    X.g = -dx * double(W);  // descending (z falls, t grows) moves toward -E.xy
    Y.g = -dy * double(H);
    if (!(std::abs(X.g) * s <= kMaxCrossings) || !(std::abs(Y.g) * s <= kMaxCrossings)) {
        out.status = ExactStatus::BudgetReached;
        return out;
    }
    const double z0 = s * (1.0 - r);
    // Split To into whole tiles and a fraction (both exact) so that the walk only ever sees
    // coordinates relative to the tile: To + 65536 tiles walks the very same numbers.
    const double tileU = std::floor(To.x), tileV = std::floor(To.y);
    // Texel-space position at the slab top, x = u*W - 0.5 (texel centres on integers).
    const double x0 = ((To.x - tileU) * double(W) - 0.5) - z0 * X.g;
    const double y0 = ((To.y - tileV) * double(H) - 0.5) - z0 * Y.g;
    X.p0 = int64_t(std::floor(x0));
    Y.p0 = int64_t(std::floor(y0));
    X.o = x0 - std::floor(x0);
    Y.o = y0 - std::floor(y0);

    AxisGrid gridX, gridY;
    gridX.size = W, gridX.repeat = repeat, gridX.cells = repeat ? W : W + 1;
    gridY.size = H, gridY.repeat = repeat, gridY.cells = repeat ? H : H + 1;
    if (!repeat) {
        gridX.base = int64_t(std::clamp(tileU * double(W), -kMaxBase, kMaxBase));
        gridY.base = int64_t(std::clamp(tileV * double(H), -kMaxBase, kMaxBase));
    }

    const int top = mPyramid->levelCount() - 1;
    const std::vector<float>& texels = map.texels();
    auto finish = [&](int64_t px, double a, int64_t py, double b, double t) {
        out.status = ExactStatus::Hit;
        out.uv = glm::dvec2(tileU + (double(px) + a + 0.5) / double(W),
                            tileV + (double(py) + b + 0.5) / double(H));
        out.z = std::max(z0 - t, -s * r);
        return out;
    };

    // No relief above the map's max: start where the ray comes down to it (less a few ulps, so
    // that a tangency at the very top is not stepped over by rounding).
    const double globalMax = double(mPyramid->level(top).maxHeight[0]);
    double t = std::max(0.0, s * (1.0 - globalMax) - 8.0 * std::numeric_limits<double>::epsilon() * s);
    int64_t nx = X.count(t, 0), ny = Y.count(t, 0);
    auto advance = [&](double tNew) {
        t = tNew;
        nx = X.count(t, nx);
        ny = Y.count(t, ny);
    };

    const int64_t budget = options.workBudget;
    int level = top;
    int64_t& work = out.work;
    for (;;) {
        if (work >= budget) {
            out.status = ExactStatus::BudgetReached;
            return out;
        }
        ++work;
        const int64_t px = X.patch(nx), py = Y.patch(ny);
        const int64_t cx = gridX.cell(px), cy = gridY.cell(py);
        if (level > 0) {
            int64_t xLo, xHi, yLo, yHi;
            gridX.box(px, cx, level, xLo, xHi);
            gridY.box(py, cy, level, yLo, yHi);
            const double tExit = std::min(X.exitT(xLo, xHi), Y.exitT(yLo, yHi));
            const MaxPyramid::Level& node = mPyramid->level(level);
            const double maxH = double(
                node.maxHeight[size_t(cy >> level) * size_t(node.width) + size_t(cx >> level)]);
            // tExit >= s: the node holds the slab bottom, which is never above the relief.
            if (tExit < s && z0 - tExit > s * (maxH - r)) {
                advance(tExit);
                level = std::min(level + 1, top);
            } else {
                --level;
            }
            continue;
        }

        // Level 0: the exact test of patch (px, py) over the t-interval the ray spends in it.
        int64_t i0, i1, j0, j1;
        gridX.corners(cx, i0, i1);
        gridY.corners(cy, j0, j1);
        const bool boundedX = gridX.bounded(cx), boundedY = gridY.bounded(cy);
        int64_t xLo, xHi, yLo, yHi;  // [p, p], or a clamp strip open on its outer side
        gridX.box(px, cx, 0, xLo, xHi);
        gridY.box(py, cy, 0, yLo, yHi);
        const double tOut = std::min({X.exitT(xLo, xHi), Y.exitT(yLo, yHi), s});
        const double h00 = texels[size_t(j0 * W + i0)], h10 = texels[size_t(j0 * W + i1)];
        const double h01 = texels[size_t(j1 * W + i0)], h11 = texels[size_t(j1 * W + i1)];
        // Along an unbounded clamp strip h does not depend on that coordinate: keep it at 0.
        const double aIn = boundedX ? X.local(nx, t) : 0.0;
        const double bIn = boundedY ? Y.local(ny, t) : 0.0;
        const double da = boundedX ? X.local(nx, tOut) - aIn : 0.0;
        const double db = boundedY ? Y.local(ny, tOut) - bIn : 0.0;
        const double dt = tOut - t;
        const double c1 = h10 - h00, c2 = h01 - h00, c3 = (h00 - h10) - (h01 - h11);
        const double hIn = (h00 * (1 - aIn) + h10 * aIn) * (1 - bIn) + (h01 * (1 - aIn) + h11 * aIn) * bIn;
        const double patchMax = std::max(std::max(h00, h10), std::max(h01, h11));
        double sigma = -1.0;
        if (z0 - tOut <= s * (patchMax - r)) {  // else the ray stays above the whole patch
            const double C = (z0 - t) - s * (hIn - r);
            const double B = -dt - s * ((c1 + c3 * bIn) * da + (c2 + c3 * aIn) * db);
            const double A = -s * c3 * da * db;
            sigma = firstRoot(A, B, C);
        }
        // The slab bottom is on or below the relief (h >= 0): if rounding kept q(1) a hair above
        // zero there, B is the bottom point.
        if (sigma < 0 && tOut >= s) sigma = 1.0;
        if (sigma >= 0) {
            const double tHit = t + sigma * dt;
            const int64_t hx = boundedX ? nx : X.count(tHit, nx);
            const int64_t hy = boundedY ? ny : Y.count(tHit, ny);
            const double a = boundedX ? aIn + sigma * da : X.local(hx, tHit);
            const double b = boundedY ? bIn + sigma * db : Y.local(hy, tHit);
            return finish(X.patch(hx), a, Y.patch(hy), b, tHit);
        }
        advance(tOut);
        level = std::min(1, top);
    }
}

}  // namespace plab
