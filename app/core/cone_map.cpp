// Relaxed cone map build (see cone_map.h for the guarantee and the bound): best-first branch and
// bound over the max pyramid per apex cell, rows split over the hardware threads; and its cache.
#include "core/cone_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <queue>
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
    double lipGlobal = 0.0;

    // Per pyramid node, over the cells below it that can hold an exit (a nonzero gradient: where
    // the patch is flat no ray leaves the solid, the leaf bound is infinite): their highest point
    // and the hull of their gradient intervals. A node with no such cell is `empty`. These make the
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
        nodes.resize(size_t(p.levelCount()));
        nodes[0].resize(cells.size());
        for (size_t i = 0; i < cells.size(); ++i) {
            const CellInfo& c = cells[i];
            if (c.gu.lo == 0.0 && c.gu.hi == 0.0 && c.gv.lo == 0.0 && c.gv.hi == 0.0) continue;
            nodes[0][i] = {c.hMax, c.gu, c.gv};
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

    // uv box of cells [x0, x1] x [y0, y1] of tile (tx, ty).
    void box(int x0, int x1, int y0, int y1, int tx, int ty, Interval& bu, Interval& bv) const {
        bu = detail::cellSpan(x0, x1, W, repeat);
        bv = detail::cellSpan(y0, y1, H, repeat);
        bu.lo += tx, bu.hi += tx, bv.lo += ty, bv.hi += ty;
    }

    // The bound of target cell (kx, ky) in tile (tx, ty) against apex cell (ax, ay) of tile 0.
    double leafBound(int ax, int ay, int kx, int ky, int tx, int ty) const {
        const CellInfo& apex = cell(ax, ay);
        const CellInfo& k = cell(kx, ky);
        if (!(k.hMax > apex.hMin)) return kInf;  // never above any apex of P
        Interval pu, pv, ku, kv;
        box(ax, ax, ay, ay, 0, 0, pu, pv);
        box(kx, kx, ky, ky, tx, ty, ku, kv);
        // Directions X - a over a in P, X in K; grad h . (X - a) >= 0 everywhere: no exit in K.
        const Interval du{ku.lo - pu.hi, ku.hi - pu.lo}, dv{kv.lo - pv.hi, kv.hi - pv.lo};
        if (detail::minProduct(k.gu, du) + detail::minProduct(k.gv, dv) >= 0.0) return kInf;
        // Lipschitz bound over the cells a segment a..X can cross: the 2x2 block when they touch.
        const int rx = kx + tx * cellsX - ax, ry = ky + ty * cellsY - ay;  // unwrapped offsets
        double lip = lipGlobal;
        if (std::abs(rx) <= 1 && std::abs(ry) <= 1) {
            lip = 0.0;
            for (int oy = std::min(0, ry); oy <= std::max(0, ry); ++oy)
                for (int ox = std::min(0, rx); ox <= std::max(0, rx); ++ox) {
                    int cx = ax + ox, cy = ay + oy;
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
        const double d = detail::length(detail::gap(pu, ku), detail::gap(pv, kv));
        const double rise = double(k.hMax) - double(apex.hMin);
        return std::max(d / rise, lip > 0.0 ? 1.0 / lip : kInf);
    }

    struct Node {
        double bound;
        int level, nx, ny, tx, ty;
        bool operator>(const Node& o) const { return bound > o.bound; }
    };

    double nodeBound(int ax, int ay, const Node& n) const {
        const NodeInfo& info = node(n.level, n.nx, n.ny);
        const CellInfo& apex = cell(ax, ay);
        if (info.empty() || !(info.hMax > apex.hMin)) return kInf;
        const int x0 = n.nx << n.level, y0 = n.ny << n.level;
        const int x1 = std::min(x0 + (1 << n.level), cellsX) - 1, y1 = std::min(y0 + (1 << n.level), cellsY) - 1;
        Interval pu, pv, ku, kv;
        box(ax, ax, ay, ay, 0, 0, pu, pv);
        box(x0, x1, y0, y1, n.tx, n.ty, ku, kv);
        // The leaf's directional test over the node's gradient hull and box: no exit anywhere below.
        const Interval du{ku.lo - pu.hi, ku.hi - pu.lo}, dv{kv.lo - pv.hi, kv.hi - pv.lo};
        if (detail::minProduct(info.gu, du) + detail::minProduct(info.gv, dv) >= 0.0) return kInf;
        const double d = detail::length(detail::gap(pu, ku), detail::gap(pv, kv));
        return std::max(d / (double(info.hMax) - double(apex.hMin)), lipGlobal > 0.0 ? 1.0 / lipGlobal : kInf);
    }

    // The leaf (target cell and tile) that set a cell's ratio: its bound for the next cell is a
    // valid starting upper bound (it is one of that cell's candidates), and usually a tight one,
    // since neighbouring apexes are limited by the same feature; the search then prunes at once.
    // The result is unchanged: branch and bound returns the minimum whatever upper bound it starts from.
    struct Leaf {
        int nx = -1, ny = 0, tx = 0, ty = 0;
    };

    float ratio(int ax, int ay, Leaf& hint) const {
        double best = kConeRatioMax;
        if (hint.nx >= 0) best = std::min(best, leafBound(ax, ay, hint.nx, hint.ny, hint.tx, hint.ty));
        std::priority_queue<Node, std::vector<Node>, std::greater<Node>> queue;
        const int top = pyramid.levelCount() - 1;
        // Repeat: the relief tiles the plane; a cone at most kConeRatioMax wide reaches one tile
        // beyond its own, so tiles -2..2 cover it. Clamp: one unbounded "tile".
        const int reach = repeat ? 2 : 0;
        for (int ty = -reach; ty <= reach; ++ty)
            for (int tx = -reach; tx <= reach; ++tx) {
                Node n{0.0, top, 0, 0, tx, ty};
                n.bound = nodeBound(ax, ay, n);
                if (n.bound < best) queue.push(n);
            }
        while (!queue.empty()) {
            const Node n = queue.top();
            queue.pop();
            if (n.bound >= best) break;
            if (n.level == 0) {
                const double b = leafBound(ax, ay, n.nx, n.ny, n.tx, n.ty);
                if (b < best) best = b, hint = {n.nx, n.ny, n.tx, n.ty};
                continue;
            }
            const MaxPyramid::Level& fine = pyramid.level(n.level - 1);
            for (int oy = 0; oy < 2; ++oy)
                for (int ox = 0; ox < 2; ++ox) {
                    Node c{0.0, n.level - 1, n.nx * 2 + ox, n.ny * 2 + oy, n.tx, n.ty};
                    if (c.nx >= fine.width || c.ny >= fine.height) continue;
                    c.bound = c.level == 0 ? leafBound(ax, ay, c.nx, c.ny, c.tx, c.ty) : nodeBound(ax, ay, c);
                    // (A leaf is queued with its exact bound and taken, in order, above.)
                    if (c.bound < best) queue.push(c);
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
                        for (int kx = 0; kx < b.cellsX; ++kx) best = std::min(best, b.leafBound(ax, ay, kx, ky, tx, ty));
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
            for (int y = k; y < mHeight; y += threads) {
                Builder::Leaf hint;  // carried along the row
                for (int x = 0; x < mWidth; ++x) mRatio[size_t(y) * size_t(mWidth) + size_t(x)] = b.ratio(x, y, hint);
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
