// Distance volume build (see distance_volume.h): per voxel, best-first branch and bound over the
// max pyramid's nodes in the tiles the distance can reach; rows split over hardware threads.
#include "core/distance_volume.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <queue>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "core/recent_cache.h"
#include "core/cell_geometry.h"

namespace plab {
namespace {

using detail::Interval;
using detail::kInf;

struct Builder {
    const MaxPyramid& pyramid;
    bool repeat;
    int W, H, cellsX, cellsY;
    double s;

    Builder(const HeightMap& m, Wrap w, const MaxPyramid& p, double heightScale)
        : pyramid(p), repeat(w == Wrap::Repeat), W(m.width()), H(m.height()), cellsX(p.level(0).width),
          cellsY(p.level(0).height), s(heightScale) {}

    double bound(double u, double v, double w, int level, int nx, int ny, int tx, int ty) const {
        const int x0 = nx << level, y0 = ny << level;
        const int x1 = std::min(x0 + (1 << level), cellsX) - 1, y1 = std::min(y0 + (1 << level), cellsY) - 1;
        Interval bu = detail::cellSpan(x0, x1, W, repeat), bv = detail::cellSpan(y0, y1, H, repeat);
        const double gu = std::max({0.0, (bu.lo + tx) - u, u - (bu.hi + tx)});
        const double gv = std::max({0.0, (bv.lo + ty) - v, v - (bv.hi + ty)});
        const double dz = s * std::max(0.0, w - double(pyramid.level(level).at(nx, ny)));
        return std::sqrt(gu * gu + gv * gv + dz * dz);
    }

    struct Node {
        double bound;
        int level, nx, ny, tx, ty;
        bool operator>(const Node& o) const { return bound > o.bound; }
    };

    double distance(double u, double v, double w) const {
        // The solid holds (u, v, 0) (h >= 0), so d <= s * w: only tiles within that reach count.
        double best = s * w;
        if (best <= 0.0) return 0.0;
        std::priority_queue<Node, std::vector<Node>, std::greater<Node>> queue;
        const int top = pyramid.levelCount() - 1;
        const int reach = repeat ? int(std::ceil(best)) + 1 : 0;
        for (int ty = -reach; ty <= reach; ++ty)
            for (int tx = -reach; tx <= reach; ++tx) {
                Node n{bound(u, v, w, top, 0, 0, tx, ty), top, 0, 0, tx, ty};
                if (n.bound < best) queue.push(n);
            }
        while (!queue.empty()) {
            const Node n = queue.top();
            queue.pop();
            if (n.bound >= best) break;
            if (n.level == 0) {
                best = n.bound;  // a cell's bound is its exact contribution
                break;           // best-first: nothing left can be lower
            }
            const MaxPyramid::Level& fine = pyramid.level(n.level - 1);
            for (int oy = 0; oy < 2; ++oy)
                for (int ox = 0; ox < 2; ++ox) {
                    const int cx = n.nx * 2 + ox, cy = n.ny * 2 + oy;
                    if (cx >= fine.width || cy >= fine.height) continue;
                    const Node c{bound(u, v, w, n.level - 1, cx, cy, n.tx, n.ty), n.level - 1, cx, cy, n.tx, n.ty};
                    if (c.bound < best) queue.push(c);
                }
        }
        return best;
    }
};

glm::vec3 voxelOf(glm::ivec3 size) { return glm::vec3(1.0f / float(size.x), 1.0f / float(size.y), 1.0f / float(size.z)); }

}  // namespace

DistanceVolume::DistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale,
                               const MaxPyramid& pyramid)
    : mSize(size), mHeightScale(heightScale), mWrap(wrap) {
    if (map.empty() || size.x < 1 || size.y < 1 || size.z < 1 || !(heightScale > 0.0f))
        throw std::invalid_argument("DistanceVolume: empty map, empty volume or height scale <= 0");
    const Builder b(map, wrap, pyramid, double(heightScale));
    const double hd = double(halfDiagonal());
    mDistance.assign(size_t(size.x) * size_t(size.y) * size_t(size.z), 0.0f);
    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (int k = 0; k < size.z; ++k)
                for (int j = t; j < size.y; j += threads)
                    for (int i = 0; i < size.x; ++i) {
                        const double d = b.distance((i + 0.5) / size.x, (j + 0.5) / size.y, (k + 0.5) / size.z);
                        mDistance[(size_t(k) * size_t(size.y) + size_t(j)) * size_t(size.x) + size_t(i)] =
                            float(std::max(0.0, d - hd));
                    }
        });
    for (std::thread& th : pool) th.join();
}

glm::vec3 DistanceVolume::voxel() const { return voxelOf(mSize); }

float DistanceVolume::halfDiagonal() const {
    const glm::vec3 v = voxel();
    const double z = double(v.z) * double(mHeightScale);
    return float(0.5 * std::sqrt(double(v.x) * double(v.x) + double(v.y) * double(v.y) + z * z));
}

double DistanceVolume::bruteForceBound(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale, int i,
                                       int j, int k) {
    const MaxPyramid pyramid(map, wrap);
    const Builder b(map, wrap, pyramid, double(heightScale));
    const double u = (i + 0.5) / size.x, v = (j + 0.5) / size.y, w = (k + 0.5) / size.z;
    double best = double(heightScale) * w;
    const int reach = wrap == Wrap::Repeat ? int(std::ceil(best)) + 1 : 0;
    for (int ty = -reach; ty <= reach; ++ty)
        for (int tx = -reach; tx <= reach; ++tx)
            for (int cy = 0; cy < b.cellsY; ++cy)
                for (int cx = 0; cx < b.cellsX; ++cx) best = std::min(best, b.bound(u, v, w, 0, cx, cy, tx, ty));
    return best;
}

std::shared_ptr<const DistanceVolume> cachedDistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size,
                                                           float heightScale) {
    using Key = std::tuple<uint64_t, int, int, int, int, int, int, float>;
    static RecentCache<Key, DistanceVolume> cache;
    return cache.get({map.contentHash(), map.width(), map.height(), int(wrap), size.x, size.y, size.z, heightScale}, [&] {
        return std::make_shared<const DistanceVolume>(map, wrap, size, heightScale, *cachedMaxPyramid(map, wrap));
    });
}

}  // namespace plab
