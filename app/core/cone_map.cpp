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
    // and the hull of their gradient intervals (scaled, below). A node with no such cell is `empty`. These make the
    // node bound a lower bound of every leaf bound below it, directional test included.
    struct NodeInfo {
        float hMax = -kInfF;
        Interval gu{kInf, -kInf}, gv{kInf, -kInf};
        bool empty() const { return gu.lo > gu.hi; }
    };
    static constexpr float kInfF = std::numeric_limits<float>::infinity();
    std::vector<std::vector<NodeInfo>> nodes;  // [level][ny * level width + nx]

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
            const double m = std::max({std::abs(c.gu.lo), std::abs(c.gu.hi), std::abs(c.gv.lo), std::abs(c.gv.hi)});
            if (m == 0.0) continue;
            // The directional test only asks for the sign of grad h . (X - a), which scaling grad h
            // by a positive number keeps: each cell's box is scaled to max-norm 1 before the hull,
            // so a steep cell and a gentle one facing the same way make a tight hull together.
            nodes[0][i] = {c.hMax, {c.gu.lo / m, c.gu.hi / m}, {c.gv.lo / m, c.gv.hi / m}};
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
                    n.gu = {std::min(n.gu.lo, f.gu.lo), std::max(n.gu.hi, f.gu.hi)};
                    n.gv = {std::min(n.gv.lo, f.gv.lo), std::max(n.gv.hi, f.gv.hi)};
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
    static double sharedBound(const Apex& a, double hMax, Interval gu, Interval gv, Interval ku, Interval kv) {
        if (!(hMax > a.hMin)) return kInf;
        const Interval du{ku.lo - a.pu.hi, ku.hi - a.pu.lo}, dv{kv.lo - a.pv.hi, kv.hi - a.pv.lo};
        if (detail::minProduct(gu, du) + detail::minProduct(gv, dv) >= 0.0) return kInf;
        return detail::length(detail::gap(a.pu, ku), detail::gap(a.pv, kv)) / (hMax - a.hMin);
    }

    static Interval shifted(Interval i, int t) { return {i.lo + t, i.hi + t}; }

    // The bound of target cell (kx, ky) in tile (tx, ty) against apex cell P of tile 0.
    double leafBound(const Apex& a, int kx, int ky, int tx, int ty) const {
        const CellInfo& k = cell(kx, ky);
        const double b = sharedBound(a, double(k.hMax), k.gu, k.gv, shifted(spanX[0][size_t(kx)], tx),
                                     shifted(spanY[0][size_t(ky)], ty));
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
    double nodeBound(const Apex& a, int level, int nx, int ny, int tx, int ty) const {
        const NodeInfo& info = node(level, nx, ny);
        if (info.empty()) return kInf;
        const double b = sharedBound(a, double(info.hMax), info.gu, info.gv, shifted(spanX[size_t(level)][size_t(nx)], tx),
                                     shifted(spanY[size_t(level)][size_t(ny)], ty));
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

    // Best-first branch and bound over the pyramid nodes of every tile a cone can reach. A leaf's
    // bound is exact, so it updates the best at once; a node is queued with its lower bound and
    // expanded, cheapest first, until no queued node can beat the best. `heap` is scratch space.
    float ratio(int ax, int ay, Leaf& hint, std::vector<Node>& heap) const {
        const Apex a = apex(ax, ay);
        double best = kConeRatioMax;
        if (hint.nx >= 0) best = std::min(best, leafBound(a, hint.nx, hint.ny, hint.tx, hint.ty));
        heap.clear();
        const auto later = std::greater<Node>();
        auto consider = [&](int level, int nx, int ny, int tx, int ty) {
            if (level == 0) {
                const double b = leafBound(a, nx, ny, tx, ty);
                if (b < best) best = b, hint = {nx, ny, tx, ty};
                return;
            }
            const double b = nodeBound(a, level, nx, ny, tx, ty);
            if (b < best) {
                heap.push_back({b, nx, ny, int16_t(level), int8_t(tx), int8_t(ty)});
                std::push_heap(heap.begin(), heap.end(), later);
            }
        };
        // Repeat: the relief tiles the plane; a cone at most kConeRatioMax wide reaches one tile
        // beyond its own, so tiles -2..2 cover it. Clamp: one unbounded "tile".
        const int reach = repeat ? 2 : 0;
        const int top = pyramid.levelCount() - 1;
        for (int ty = -reach; ty <= reach; ++ty)
            for (int tx = -reach; tx <= reach; ++tx) consider(top, 0, 0, tx, ty);
        while (!heap.empty() && heap.front().bound < best) {
            std::pop_heap(heap.begin(), heap.end(), later);
            const Node n = heap.back();
            heap.pop_back();
            const int level = n.level - 1;
            const int fw = pyramid.level(level).width, fh = pyramid.level(level).height;
            for (int oy = 0; oy < 2; ++oy)
                for (int ox = 0; ox < 2; ++ox) {
                    const int cx = n.nx * 2 + ox, cy = n.ny * 2 + oy;
                    if (cx < fw && cy < fh) consider(level, cx, cy, n.tx, n.ty);
                }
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
            std::vector<Builder::Node> heap;
            for (int y = k; y < mHeight; y += threads) {
                Builder::Leaf hint;  // carried along the row
                for (int x = 0; x < mWidth; ++x)
                    mRatio[size_t(y) * size_t(mWidth) + size_t(x)] = b.ratio(x, y, hint, heap);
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
