// Relaxed cone map build (see cone_map.h for the guarantee and the bound): depth-first branch and
// bound over the max pyramid per apex cell, rows split over the hardware threads; and its cache.
#include "core/cone_map.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "core/recent_cache.h"
#include "core/cell_geometry.h"

namespace plab {
namespace {

using detail::CellInfo;
using detail::Interval;
using detail::kInf;

struct Builder {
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

    // The gradient boxes themselves (unscaled, rounded outward), of every cell, flat ones too, and
    // their hulls up the pyramid: for the gradient bounds over the cells a segment can cross.
    struct GradBox {
        float guLo = kInfF, guHi = -kInfF, gvLo = kInfF, gvHi = -kInfF;
        void add(const GradBox& o) {
            guLo = std::min(guLo, o.guLo), guHi = std::max(guHi, o.guHi);
            gvLo = std::min(gvLo, o.gvLo), gvHi = std::max(gvHi, o.gvHi);
        }
    };
    std::vector<std::vector<GradBox>> grads;  // [level][ny * level width + nx]

    static float down(double x) {
        float f = float(x);
        return double(f) > x ? std::nextafter(f, -kInfF) : f;
    }
    static float up(double x) {
        float f = float(x);
        return double(f) < x ? std::nextafter(f, kInfF) : f;
    }

    Builder(const HeightMap& m, Wrap w, const MaxPyramid& p)
        : pyramid(p), repeat(w == Wrap::Repeat), W(m.width()), H(m.height()),
          cellsX(p.level(0).width), cellsY(p.level(0).height), cells(detail::cellInfos(m, w, cellsX, cellsY)) {
        for (const CellInfo& c : cells) lipGlobal = std::max(lipGlobal, c.gradNorm);
        invLipGlobal = lipGlobal > 0.0 ? 1.0 / lipGlobal : kInf;
        buildSpans();
        const size_t levels = size_t(p.levelCount());
        nodes.resize(levels);
        grads.resize(levels);
        nodes[0].resize(cells.size());
        grads[0].resize(cells.size());
        for (size_t i = 0; i < cells.size(); ++i) {
            const CellInfo& c = cells[i];
            grads[0][i] = {down(c.gu.lo), up(c.gu.hi), down(c.gv.lo), up(c.gv.hi)};
            const double s = std::max({std::abs(c.gu.lo), std::abs(c.gu.hi), std::abs(c.gv.lo), std::abs(c.gv.hi)});
            if (s > 0.0) nodes[0][i] = {c.hMax, down(c.gu.lo / s), up(c.gu.hi / s), down(c.gv.lo / s), up(c.gv.hi / s)};
        }
        for (size_t k = 1; k < levels; ++k) {
            const MaxPyramid::Level &fine = p.level(int(k) - 1), &coarse = p.level(int(k));
            nodes[k].resize(size_t(coarse.width) * size_t(coarse.height));
            grads[k].resize(nodes[k].size());
            for (int y = 0; y < fine.height; ++y)
                for (int x = 0; x < fine.width; ++x) {
                    const size_t from = size_t(y) * size_t(fine.width) + size_t(x);
                    const size_t to = size_t(y / 2) * size_t(coarse.width) + size_t(x / 2);
                    grads[k][to].add(grads[k - 1][from]);
                    const NodeInfo& f = nodes[k - 1][from];
                    if (f.empty()) continue;
                    NodeInfo& n = nodes[k][to];
                    n.hMax = std::max(n.hMax, f.hMax);
                    n.guLo = std::min(n.guLo, f.guLo), n.guHi = std::max(n.guHi, f.guHi);
                    n.gvLo = std::min(n.gvLo, f.gvLo), n.gvHi = std::max(n.gvHi, f.gvHi);
                }
        }
    }

    // A cover of the cells [x0, x1] x [y0, y1] (unwrapped cell indices, tiles side by side under
    // repeat): every node of one level that meets them, the level the least whose nodes are as
    // long as the block, so a block meets at most two per axis and wrapped piece. A block inside
    // another is covered by descendants of the other's cover: the hull below only grows with the block.
    GradBox regionHull(int x0, int x1, int y0, int y1) const {
        // One axis: the pieces [lo, hi] of the wrapped block (two where it crosses the tile edge).
        auto pieces = [this](int lo, int hi, int n, int (&out)[4]) {
            if (!repeat) {
                out[0] = std::clamp(lo, 0, n - 1), out[1] = std::clamp(hi, 0, n - 1);
                return 1;
            }
            if (hi - lo + 1 >= n) {
                out[0] = 0, out[1] = n - 1;
                return 1;
            }
            while (lo < 0) lo += n, hi += n;  // unwrapped cells lie within a few tiles of tile 0
            while (lo >= n) lo -= n, hi -= n;
            if (hi < n) {
                out[0] = lo, out[1] = hi;
                return 1;
            }
            out[0] = lo, out[1] = n - 1, out[2] = 0, out[3] = hi - n;
            return 2;
        };
        int px[4], py[4];
        const int nx = pieces(x0, x1, cellsX, px), ny = pieces(y0, y1, cellsY, py);
        const int len = std::max(std::min(x1 - x0 + 1, cellsX), std::min(y1 - y0 + 1, cellsY));
        const int level = std::min(int(std::bit_width(unsigned(len - 1))), pyramid.levelCount() - 1);
        const int w = pyramid.level(level).width;
        const GradBox* row = grads[size_t(level)].data();
        GradBox hull;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                for (int y = py[2 * j] >> level; y <= py[2 * j + 1] >> level; ++y)
                    for (int x = px[2 * i] >> level; x <= px[2 * i + 1] >> level; ++x)
                        hull.add(row[size_t(y) * size_t(w) + size_t(x)]);
        return hull;
    }

    // Lower bounds on |X - a| / (h(X) - h(a)) from the gradients over the cells [x0, x1] x [y0, y1]
    // holding every segment a..X: 1 / (largest |grad h|); and 1 / (diameter of the gradients):
    // along the segment h rises by the integral of grad h . (X - a), and at an exit grad h . (X - a)
    // < 0, so the rise is below |X - a| times the spread of grad h (no exit at all on a plane).
    double gradientTerm(int x0, int x1, int y0, int y1) const {
        const GradBox g = regionHull(x0, x1, y0, y1);
        const double mu = std::max(std::abs(double(g.guLo)), std::abs(double(g.guHi)));
        const double mv = std::max(std::abs(double(g.gvLo)), std::abs(double(g.gvHi)));
        const double lip = std::sqrt(mu * mu + mv * mv);
        const double su = double(g.guHi) - double(g.guLo), sv = double(g.gvHi) - double(g.gvLo);
        const double spread = std::sqrt(su * su + sv * sv);
        return std::max({invLipGlobal, lip > 0.0 ? 1.0 / lip : kInf, spread > 0.0 ? 1.0 / spread : kInf});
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
        // Gradient bounds over the cells a segment a..X can cross: the block from P to K.
        const int ux = kx + tx * cellsX, uy = ky + ty * cellsY;  // unwrapped K
        double term = gradientTerm(std::min(a.ax, ux), std::max(a.ax, ux), std::min(a.ay, uy), std::max(a.ay, uy));
        // When they touch, the largest gradient norm of the (at most) 2x2 cells themselves.
        const int rx = ux - a.ax, ry = uy - a.ay;
        if (std::abs(rx) <= 1 && std::abs(ry) <= 1) {
            double lip = 0.0;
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
            term = std::max(term, lip > 0.0 ? 1.0 / lip : kInf);
        }
        return std::max(b, term);
    }

    // A lower bound of leafBound over every cell below node (level, nx, ny) of tile (tx, ty): the
    // shared bound over the node's hull (NodeInfo), and the gradient term over the block from P to
    // the node, which holds every leaf's block (or 1 / global Lip, below every leaf's term).
    double nodeBound(const Apex& a, int level, int nx, int ny, int tx, int ty, double cutoff = kInf) const {
        const NodeInfo& info = node(level, nx, ny);
        if (info.empty()) return kInf;
        const double b = sharedBound(a, double(info.hMax), info.gu(), info.gv(), shifted(spanX[size_t(level)][size_t(nx)], tx),
                                     shifted(spanY[size_t(level)][size_t(ny)], ty), cutoff);
        if (b == kInf) return kInf;
        // Above level 1 the block from P to the node spans many cells, its gradient spread is near
        // the map's and the term seldom prunes: 1 / global Lip is the cheaper lower bound there
        // (measured side by side: the gradient term at every level made the 512^2 single-hemisphere
        // build 1.2x slower, at levels 0-2 1.1x).
        if (level > 1) return std::max(b, invLipGlobal);
        const int x0 = (nx << level) + tx * cellsX, y0 = (ny << level) + ty * cellsY;
        const int x1 = std::min((nx + 1) << level, cellsX) - 1 + tx * cellsX;
        const int y1 = std::min((ny + 1) << level, cellsY) - 1 + ty * cellsY;
        return std::max(b, gradientTerm(std::min(a.ax, x0), std::max(a.ax, x1), std::min(a.ay, y0), std::max(a.ay, y1)));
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
    };

    // Depth-first branch and bound over the pyramid nodes of every tile a cone can reach, the
    // children of a node taken cheapest first. A leaf's bound is exact, so it updates the best at
    // once; a node is expanded while its lower bound beats the best by more than the slack
    // kConeSearchSlack, and the answer is best / (1 + slack): every pruned node's bound is at
    // least that, so the answer is at most the minimum over all leaves (a valid ratio) and at
    // least that minimum / (1 + slack). The slack spares the search from proving near-ties, which
    // with wide cones is most of its work. With the hint the best is usually final from the start,
    // and depth first then expands what best first would, without the cost of a priority queue.
    // `stack` is scratch space.
    float ratio(int ax, int ay, Leaf& hint, std::vector<Node>& stack) const {
        const Apex a = apex(ax, ay);
        constexpr double grow = 1.0 + kConeSearchSlack;
        double best = double(kConeRatioMax) * grow;  // so that the cap itself comes back as kConeRatioMax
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
            const double b = nodeBound(a, level, nx, ny, tx, ty, best / grow);
            if (b * grow < best) stack.push_back({b, nx, ny, int16_t(level), int8_t(tx), int8_t(ty)});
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
            if (n.bound * grow >= best) continue;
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
        return down(std::min(best / grow, double(kConeRatioMax)));  // rounded down: never wider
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

ConeMap::ConeMap(const HeightMap& map, Wrap wrap, const MaxPyramid& pyramid, const WorkControl& control) {
    const Builder b(map, wrap, pyramid);
    mWidth = b.cellsX;
    mHeight = b.cellsY;
    mRatio.assign(size_t(mWidth) * size_t(mHeight), 0.0f);
    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> pool;
    std::atomic<int> rowsDone{0};
    for (int k = 0; k < threads; ++k)
        pool.emplace_back([&, k] {
            std::vector<Builder::Node> stack;
            for (int y = k; y < mHeight; y += threads) {
                if (control.cancelled()) return;  // thrown below, on the calling thread
                control.report(double(rowsDone.fetch_add(1, std::memory_order_relaxed)) / double(mHeight));
                Builder::Leaf hint;  // carried along the row
                for (int x = 0; x < mWidth; ++x)
                    mRatio[size_t(y) * size_t(mWidth) + size_t(x)] = b.ratio(x, y, hint, stack);
            }
        });
    for (std::thread& t : pool) t.join();
    control.throwIfCancelled();
    control.report(1.0);
}

std::shared_ptr<const ConeMap> cachedConeMap(const HeightMap& map, Wrap wrap, const WorkControl& control) {
    using Key = std::tuple<uint64_t, int, int, int>;
    static RecentCache<Key, ConeMap> cache;
    return cache.get({map.contentHash(), map.width(), map.height(), int(wrap)},
                     [&] {
        // The pyramid is ms where the cone map is seconds: its fraction would only flicker.
        const std::shared_ptr<const MaxPyramid> pyramid = cachedMaxPyramid(map, wrap, control.cancelOnly());
        return std::make_shared<const ConeMap>(map, wrap, *pyramid, control);
    });
}

}  // namespace plab
