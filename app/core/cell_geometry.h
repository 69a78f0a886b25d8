// Internal to the cone map builder (cone_map.cpp): the uv boxes, height
// bounds and gradient intervals of max-pyramid cells, for branch-and-bound searches. Not an API.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/heightmap.h"
#include "core/max_pyramid.h"

namespace plab::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Interval {
    double lo = 0.0, hi = 0.0;
};

// Along one axis of n texels: the uv interval of level-0 cells [c0, c1] (core/max_pyramid.h).
inline Interval cellSpan(int c0, int c1, int n, bool repeat) {
    if (repeat) return {(c0 + 0.5) / n, (c1 + 1.5) / n};
    return {c0 == 0 ? -kInf : (c0 - 0.5) / n, c1 == n ? kInf : (c1 + 0.5) / n};
}

// Gap between two intervals (0 when they overlap or touch).
inline double gap(Interval a, Interval b) { return std::max({0.0, b.lo - a.hi, a.lo - b.hi}); }

// Lowest value of x * y over x in a, y in b, with 0 * inf taken as 0 (a zero gradient component
// contributes nothing however far away the cell is).
inline double minProduct(Interval a, Interval b) {
    const double p0 = a.lo * b.lo, p1 = a.lo * b.hi, p2 = a.hi * b.lo, p3 = a.hi * b.hi;
    if (!std::isnan(p0 + p1 + p2 + p3)) return std::min(std::min(p0, p1), std::min(p2, p3));
    // Only with an infinite end (clamp's outer cells): take 0 * inf as 0.
    auto mul = [](double x, double y) { return (x == 0.0 || y == 0.0) ? 0.0 : x * y; };
    return std::min({mul(a.lo, b.lo), mul(a.lo, b.hi), mul(a.hi, b.lo), mul(a.hi, b.hi)});
}

// Per level-0 cell: height bounds and the gradient (per uv unit) intervals of its bilinear patch.
struct CellInfo {
    float hMin = 0.0f, hMax = 0.0f;
    Interval gu, gv;      // dh/du, dh/dv over the patch
    double gradNorm = 0;  // bound on |grad h| over the patch
};

inline std::vector<CellInfo> cellInfos(const HeightMap& map, Wrap wrap, int cellsX, int cellsY) {
    const int W = map.width(), H = map.height();
    auto corners = [wrap](int c, int n, int& i0, int& i1) {
        int64_t a, b;
        cellCorners(c, n, wrap, a, b);
        i0 = int(a), i1 = int(b);
    };
    std::vector<CellInfo> out(size_t(cellsX) * size_t(cellsY));
    for (int cy = 0; cy < cellsY; ++cy) {
        int j0, j1;
        corners(cy, H, j0, j1);
        for (int cx = 0; cx < cellsX; ++cx) {
            int i0, i1;
            corners(cx, W, i0, i1);
            const double h00 = map.texel(i0, j0, wrap), h10 = map.texel(i1, j0, wrap);
            const double h01 = map.texel(i0, j1, wrap), h11 = map.texel(i1, j1, wrap);
            CellInfo& c = out[size_t(cy) * size_t(cellsX) + size_t(cx)];
            c.hMin = float(std::min({h00, h10, h01, h11}));
            c.hMax = float(std::max({h00, h10, h01, h11}));
            // h = h00 + c1 a + c2 b + c3 a b over the patch, a = (u*W - .5) - i: dh/du = (c1 + c3 b) W.
            const double c1 = h10 - h00, c2 = h01 - h00, c3 = (h00 - h10) - (h01 - h11);
            c.gu = {std::min(c1, c1 + c3) * W, std::max(c1, c1 + c3) * W};
            c.gv = {std::min(c2, c2 + c3) * H, std::max(c2, c2 + c3) * H};
            const double mu = std::max(std::abs(c.gu.lo), std::abs(c.gu.hi));
            const double mv = std::max(std::abs(c.gv.lo), std::abs(c.gv.hi));
            c.gradNorm = std::sqrt(mu * mu + mv * mv);
        }
    }
    return out;
}

}  // namespace plab::detail
