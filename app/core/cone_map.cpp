// Relaxed cone map build (see cone_map.h for the guarantee and the bound): best-first branch and
// bound over the max pyramid per apex cell, rows split over the hardware threads; and its cache.
#include "core/cone_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "core/cell_geometry.h"

namespace plab {
namespace {

using detail::CellInfo;
using detail::Interval;
using detail::kInf;

struct Builder {
    const HeightMap& map;
    Wrap wrap;
    const MaxPyramid& pyramid;
    bool repeat;
    int W, H, cellsX, cellsY;
    std::vector<CellInfo> cells;
    double lipGlobal = 0.0, invLipGlobal = kInf;

    // Per pyramid node, over the cells below it that can hold an exit (a nonzero gradient: where
    // the patch is flat no ray leaves the solid, the leaf bound is infinite): their highest point
    // and the hull of their gradient directions. The directional test only asks for the sign of
    // grad h . (X - a), which scaling grad h by a positive number keeps, so each cell's gradient
    // box is scaled to max-norm 1 (a steep cell and a gentle one facing the same way then make a
    // tight hull together) and rounded outward to float (so its cone of directions still holds
    // every gradient of the patch). The leaf test reads the same level-0 boxes, so every node test
    // is implied by the tests of the leaves below it, in floating point too: node hulls contain
    // the leaf boxes exactly, spans are nested exactly, and rounded products and sums are monotone.
    // A node with no exit-capable cell is `empty`.
    struct NodeInfo {
        float hMax = -kInfF;
        float guLo = kInfF, guHi = -kInfF, gvLo = kInfF, gvHi = -kInfF;
        bool empty() const { return guLo > guHi; }
        Interval gu() const { return {guLo, guHi}; }
        Interval gv() const { return {gvLo, gvHi}; }
    };
    static constexpr float kInfF = std::numeric_limits<float>::infinity();
    std::vector<std::vector<NodeInfo>> nodes;  // [level][ny * level width + nx]

    static float down(double x) {
        float f = float(x);
        return double(f) > x ? std::nextafter(f, -kInfF) : f;
    }
    static float up(double x) {
        float f = float(x);
        return double(f) < x ? std::nextafter(f, kInfF) : f;
    }

    Builder(const HeightMap& m, Wrap w, const MaxPyramid& p)
        : map(m), wrap(w), pyramid(p), repeat(w == Wrap::Repeat), W(m.width()), H(m.height()),
          cellsX(p.level(0).width), cellsY(p.level(0).height), cells(detail::cellInfos(m, w, cellsX, cellsY)) {
        for (const CellInfo& c : cells) lipGlobal = std::max(lipGlobal, c.gradNorm);
        invLipGlobal = lipGlobal > 0.0 ? 1.0 / lipGlobal : kInf;
        buildSpans();
        nodes.resize(size_t(p.levelCount()));
        nodes[0].resize(cells.size());
        for (size_t i = 0; i < cells.size(); ++i) {
            const CellInfo& c = cells[i];
            const double s = std::max({std::abs(c.gu.lo), std::abs(c.gu.hi), std::abs(c.gv.lo), std::abs(c.gv.hi)});
            if (s == 0.0) continue;
            nodes[0][i] = {c.hMax, down(c.gu.lo / s), up(c.gu.hi / s), down(c.gv.lo / s), up(c.gv.hi / s)};
        }
        for (int k = 1; k < p.levelCount(); ++k) {
            const MaxPyramid::Level &fine = p.level(k - 1), &coarse = p.level(k);
            nodes[size_t(k)].resize(size_t(coarse.width) * size_t(coarse.height));
            for (int y = 0; y < fine.height; ++y)
                for (int x = 0; x < fine.width; ++x) {
                    const NodeInfo& f = nodes[size_t(k - 1)][size_t(y) * size_t(fine.width) + size_t(x)];
                    if (f.empty()) continue;
                    NodeInfo& n = nodes[size_t(k)][size_t(y / 2) * size_t(coarse.width) + size_t(x / 2)];
                    n.hMax = std::max(n.hMax, f.hMax);
                    n.guLo = std::min(n.guLo, f.guLo), n.guHi = std::max(n.guHi, f.guHi);
                    n.gvLo = std::min(n.gvLo, f.gvLo), n.gvHi = std::max(n.gvHi, f.gvHi);
                }
        }
    }
    const NodeInfo& node(int level, int nx, int ny) const {
        return nodes[size_t(level)][size_t(ny) * size_t(pyramid.level(level).width) + size_t(nx)];
    }

    const CellInfo& cell(int cx, int cy) const { return cells[size_t(cy) * size_t(cellsX) + size_t(cx)]; }

    // What the bounds need of the apex cell P, computed once per cell.
    struct Apex {
        int ax, ay;
        double hMin;
        Interval pu, pv;  // P's uv box (tile 0)
    };
    Apex apex(int ax, int ay) const {
        return {ax, ay, double(cell(ax, ay).hMin), spanX[0][size_t(ax)], spanY[0][size_t(ay)]};
    }

    // uv spans (tile 0) of every node of every level along u and along v.
    std::vector<std::vector<Interval>> spanX, spanY;
    void buildSpans() {
        for (int k = 0; k < pyramid.levelCount(); ++k) {
            const MaxPyramid::Level& lv = pyramid.level(k);
            auto& sx = spanX.emplace_back(size_t(lv.width));
            auto& sy = spanY.emplace_back(size_t(lv.height));
            for (int i = 0; i < lv.width; ++i)
                sx[size_t(i)] = detail::cellSpan(i << k, std::min((i + 1) << k, cellsX) - 1, W, repeat);
            for (int j = 0; j < lv.height; ++j)
                sy[size_t(j)] = detail::cellSpan(j << k, std::min((j + 1) << k, cellsY) - 1, H, repeat);
        }
    }

    // The part of the bound a leaf and a node share: infinite when no point of the cells' box in
    // tile (tx, ty) with height hMax and gradients in (gu, gv) can be an exit for an apex in P
    // (never above P's lowest apex; or grad h . (X - a) >= 0 for every a in P, X in the box),
    // else the distance-over-rise term dist(P, box) / (hMax - minh(P)).
    // It may also return kInf when the term is certainly at least `cutoff` (which a search has
    // already beaten): the squared test is cheaper, and its 1e-9 margin dwarfs its rounding, so a
    // value the exact division would put below the cutoff is never dropped.
    static double sharedBound(const Apex& a, double hMax, Interval gu, Interval gv, Interval ku, Interval kv,
                              double cutoff) {
        if (!(hMax > a.hMin)) return kInf;
        const double rise = hMax - a.hMin;
        const double gu2 = detail::gap(a.pu, ku), gv2 = detail::gap(a.pv, kv);
        const double d2 = gu2 * gu2 + gv2 * gv2, limit = cutoff * rise;
        if (d2 > limit * limit * (1.0 + 1e-9)) return kInf;
        const Interval du{ku.lo - a.pu.hi, ku.hi - a.pu.lo}, dv{kv.lo - a.pv.hi, kv.hi - a.pv.lo};
        if (detail::minProduct(gu, du) + detail::minProduct(gv, dv) >= 0.0) return kInf;
        return std::sqrt(d2) / rise;
    }

    static Interval shifted(Interval i, int t) { return {i.lo + t, i.hi + t}; }

    // The bound of target cell (kx, ky) in tile (tx, ty) against apex cell P of tile 0.
    double leafBound(const Apex& a, int kx, int ky, int tx, int ty, double cutoff = kInf) const {
        const NodeInfo& k = node(0, kx, ky);
        if (k.empty()) return kInf;
        const double b = sharedBound(a, double(k.hMax), k.gu(), k.gv(), shifted(spanX[0][size_t(kx)], tx),
                                     shifted(spanY[0][size_t(ky)], ty), cutoff);
        if (b == kInf) return kInf;
        // Lipschitz bound over the cells a segment a..X can cross: the 2x2 block when they touch.
        const int rx = kx + tx * cellsX - a.ax, ry = ky + ty * cellsY - a.ay;  // unwrapped offsets
        double lip = lipGlobal;
        if (std::abs(rx) <= 1 && std::abs(ry) <= 1) {
            lip = 0.0;
            for (int oy = std::min(0, ry); oy <= std::max(0, ry); ++oy)
                for (int ox = std::min(0, rx); ox <= std::max(0, rx); ++ox) {
                    int cx = a.ax + ox, cy = a.ay + oy;
                    if (repeat) {
                        cx = (cx % cellsX + cellsX) % cellsX;
                        cy = (cy % cellsY + cellsY) % cellsY;
                    } else {
                        cx = std::clamp(cx, 0, cellsX - 1);
                        cy = std::clamp(cy, 0, cellsY - 1);
                    }
                    lip = std::max(lip, cell(cx, cy).gradNorm);
                }
        }
        return std::max(b, lip > 0.0 ? 1.0 / lip : kInf);
    }

    // A lower bound of leafBound over every cell below node (level, nx, ny) of tile (tx, ty): the
    // shared bound over the node's hull (NodeInfo), and the global Lipschitz term.
    double nodeBound(const Apex& a, int level, int nx, int ny, int tx, int ty, double cutoff = kInf) const {
        const NodeInfo& info = node(level, nx, ny);
        if (info.empty()) return kInf;
        const double b = sharedBound(a, double(info.hMax), info.gu(), info.gv(), shifted(spanX[size_t(level)][size_t(nx)], tx),
                                     shifted(spanY[size_t(level)][size_t(ny)], ty), cutoff);
        return std::max(b, invLipGlobal);
    }

    // The leaf (target cell and tile) that set a cell's ratio: its bound for the next cell is a
    // valid starting upper bound (it is one of that cell's candidates), and usually a tight one,
    // since neighbouring apexes are limited by the same feature; the search then prunes at once.
    // The result is unchanged: branch and bound returns the minimum whatever upper bound it starts from.
    struct Leaf {
        int nx = -1, ny = 0, tx = 0, ty = 0;
    };

    struct Node {
        double bound;
        int nx, ny;
        int16_t level;
        int8_t tx, ty;
        bool operator>(const Node& o) const { return bound > o.bound; }
    };

    // Depth-first branch and bound over the pyramid nodes of every tile a cone can reach, the
    // children of a node taken cheapest first. A leaf's bound is exact, so it updates the best at
    // once; a node is expanded while its lower bound beats the best. With the hint the best is
    // usually final from the start, and depth first then expands what best first would, without
    // the cost of a priority queue. `stack` is scratch space.
    float ratio(int ax, int ay, Leaf& hint, std::vector<Node>& stack) const {
        const Apex a = apex(ax, ay);
        double best = kConeRatioMax;
        if (hint.nx >= 0) best = std::min(best, leafBound(a, hint.nx, hint.ny, hint.tx, hint.ty));
        stack.clear();
        // Pushes the nodes [first, stack.end()) were given in order, costliest first, so that the
        // cheapest is taken next.
        auto order = [&](size_t first) {
            std::sort(stack.begin() + std::ptrdiff_t(first), stack.end(),
                      [](const Node& l, const Node& r) { return l.bound > r.bound; });
        };
        auto consider = [&](int level, int nx, int ny, int tx, int ty) {
            if (level == 0) {
                const double b = leafBound(a, nx, ny, tx, ty, best);
                if (b < best) best = b, hint = {nx, ny, tx, ty};
                return;
            }
            const double b = nodeBound(a, level, nx, ny, tx, ty, best);
            if (b < best) stack.push_back({b, nx, ny, int16_t(level), int8_t(tx), int8_t(ty)});
        };
        // Repeat: the relief tiles the plane; a cone at most kConeRatioMax wide reaches one tile
        // beyond its own, so tiles -2..2 cover it. Clamp: one unbounded "tile".
        const int reach = repeat ? 2 : 0;
        const int top = pyramid.levelCount() - 1;
        for (int ty = -reach; ty <= reach; ++ty)
            for (int tx = -reach; tx <= reach; ++tx) consider(top, 0, 0, tx, ty);
        order(0);
        while (!stack.empty()) {
            const Node n = stack.back();
            stack.pop_back();
            if (n.bound >= best) continue;
            const int level = n.level - 1;
            const int fw = pyramid.level(level).width, fh = pyramid.level(level).height;
            const size_t first = stack.size();
            for (int oy = 0; oy < 2; ++oy)
                for (int ox = 0; ox < 2; ++ox) {
                    const int cx = n.nx * 2 + ox, cy = n.ny * 2 + oy;
                    if (cx < fw && cy < fh) consider(level, cx, cy, n.tx, n.ty);
                }
            order(first);
        }
        return float(best);
    }
};

}  // namespace

std::vector<float> ConeMap::bruteForce(const HeightMap& map, Wrap wrap) {
    const MaxPyramid pyramid(map, wrap);
    const Builder b(map, wrap, pyramid);
    const int reach = b.repeat ? 2 : 0;
    std::vector<float> out(size_t(b.cellsX) * size_t(b.cellsY));
    for (int ay = 0; ay < b.cellsY; ++ay)
        for (int ax = 0; ax < b.cellsX; ++ax) {
            double best = kConeRatioMax;
            for (int ty = -reach; ty <= reach; ++ty)
                for (int tx = -reach; tx <= reach; ++tx)
                    for (int ky = 0; ky < b.cellsY; ++ky)
                        for (int kx = 0; kx < b.cellsX; ++kx)
                            best = std::min(best, b.leafBound(b.apex(ax, ay), kx, ky, tx, ty));
            out[size_t(ay) * size_t(b.cellsX) + size_t(ax)] = float(best);
        }
    return out;
}

ConeMap::ConeMap(const HeightMap& map, Wrap wrap, const MaxPyramid& pyramid) {
    const Builder b(map, wrap, pyramid);
    mWidth = b.cellsX;
    mHeight = b.cellsY;
    mRatio.assign(size_t(mWidth) * size_t(mHeight), 0.0f);
    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k)
        pool.emplace_back([&, k] {
            std::vector<Builder::Node> stack;
            for (int y = k; y < mHeight; y += threads) {
                Builder::Leaf hint;  // carried along the row
                for (int x = 0; x < mWidth; ++x)
                    mRatio[size_t(y) * size_t(mWidth) + size_t(x)] = b.ratio(x, y, hint, stack);
            }
        });
    for (std::thread& t : pool) t.join();
}

std::shared_ptr<const ConeMap> cachedConeMap(const HeightMap& map, Wrap wrap) {
    using Key = std::tuple<uint64_t, int, int, int>;
    static std::mutex mutex;
    static std::map<Key, std::shared_ptr<const ConeMap>> cache;
    const Key key{map.contentHash(), map.width(), map.height(), int(wrap)};
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (auto it = cache.find(key); it != cache.end()) return it->second;
    }
    auto built = std::make_shared<const ConeMap>(map, wrap, *cachedMaxPyramid(map, wrap));
    std::lock_guard<std::mutex> lock(mutex);
    return cache.emplace(key, std::move(built)).first->second;
}

}  // namespace plab
