// Distance volume build (see distance_volume.h): per column the sup of the bilinear height over its
// sample square, then per layer an exact 2D Euclidean distance transform to the squares of the
// sampled function f_k, separably (x, then y) with the 1D lower envelope of parabolas of
// Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing 8
// (2012), written here from the paper's algorithm, over the squares' edges. Repeat wrap transforms
// a line padded periodically on both sides. Layers are split over hardware threads.
#include "core/distance_volume.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "core/recent_cache.h"

namespace plab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// [SECTION] sup of h over each sample square --------------------------------------------------------
// Along one axis of `texels` texels and `columns` sample columns, in texel-centre coordinates
// t = u * texels - 0.5: column i's square spans [i * texels / columns - .5, (i + 1) * texels /
// columns - .5]; h is linear along the axis between integer t, so its sup over the span is at the
// span's ends or an integer inside it. `t` holds every such point once, in order (neighbouring
// columns share their common end); column i's points are t[first[i]] .. t[first[i + 1]].
struct Breaks {
    std::vector<double> t;
    std::vector<int> first;
};

Breaks breaksOf(int texels, int columns) {
    Breaks b;
    b.t.push_back(-0.5);
    for (int i = 0; i < columns; ++i) {
        b.first.push_back(int(b.t.size()) - 1);
        const double lo = double(i) * texels / columns - 0.5, hi = double(i + 1) * texels / columns - 0.5;
        for (double n = std::floor(lo) + 1.0; n < hi; n += 1.0)
            if (n > lo) b.t.push_back(n);
        b.t.push_back(hi);
    }
    b.first.push_back(int(b.t.size()) - 1);
    return b;
}

// m(c) for every column, row-major X x Y: the largest bilinear h over the product of the x and y
// points of c's square (h is bilinear on each piece between them, so its sup is at one of them).
std::vector<double> squareMaxima(const HeightMap& map, Wrap wrap, int X, int Y) {
    const Breaks bx = breaksOf(map.width(), X), by = breaksOf(map.height(), Y);
    // Per x point: the two texel columns either side (wrapped or clamped) and the weight between.
    const size_t nx = bx.t.size();
    std::vector<int> i0(nx), i1(nx);
    std::vector<double> ax(nx);
    auto index = [wrap](int64_t i, int n) {
        if (wrap == Wrap::Repeat) return int(((i % n) + n) % n);
        return int(std::clamp<int64_t>(i, 0, n - 1));
    };
    for (size_t p = 0; p < nx; ++p) {
        const double f = std::floor(bx.t[p]);
        i0[p] = index(int64_t(f), map.width());
        i1[p] = index(int64_t(f) + 1, map.width());
        ax[p] = bx.t[p] - f;
    }
    std::vector<double> m(size_t(X) * size_t(Y), -kInf);
    std::vector<double> line(nx), colMax(static_cast<size_t>(X));
    const float* texels = map.texels().data();
    auto rowAt = [&](int row, size_t p) {
        const float* r = texels + size_t(row) * size_t(map.width());
        const double h0 = r[i0[p]], h1 = r[i1[p]];
        return h0 + (h1 - h0) * ax[p];
    };
    int j = 0;  // the first column whose y span may hold point q
    for (size_t q = 0; q < by.t.size(); ++q) {
        const double y = by.t[q], fy = std::floor(y), b = y - fy;
        const int r0 = index(int64_t(fy), map.height()), r1 = index(int64_t(fy) + 1, map.height());
        for (size_t p = 0; p < nx; ++p) {
            const double h0 = rowAt(r0, p);
            line[p] = b > 0.0 ? h0 + (rowAt(r1, p) - h0) * b : h0;
        }
        for (int i = 0; i < X; ++i)
            colMax[size_t(i)] = *std::max_element(line.begin() + bx.first[size_t(i)],
                                                  line.begin() + bx.first[size_t(i) + 1] + 1);
        // Point q belongs to the columns whose y span holds it (one, or two at a shared end).
        while (int(q) > by.first[size_t(j) + 1]) ++j;
        for (int c = j; c < Y && int(q) >= by.first[size_t(c)]; ++c) {
            double* row = m.data() + size_t(c) * size_t(X);
            for (int i = 0; i < X; ++i) row[i] = std::max(row[i], colMax[size_t(i)]);
        }
    }
    return m;
}

// [SECTION] the 1D transform --------------------------------------------------------------------
// Felzenszwalb & Huttenlocher 2012, their algorithm DT(f): d(p) = min_q a (p - q)^2 + f(q) over
// q = 0 .. n-1, for finite f, by the lower envelope of the parabolas rooted at (q, f(q)): v holds
// the envelope's parabolas, z the boundaries between them (n + 1 entries), then one scan reads the
// envelope at the increasing points p_i = i + offset, i = 0 .. m-1. `a` weighs the squared index
// distance into uv units ((1 / columns)^2). O(n + m); n >= 1.
void transform1d(const double* f, int n, double a, double offset, int m, double* d, int* v, double* z,
                 double* g) {
    for (int q = 0; q < n; ++q) g[q] = f[q] + a * double(q) * double(q);
    int k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    for (int q = 1; q < n; ++q) {
        // Where q's parabola falls below the envelope's last one, r's: s = (g_q - g_r) / (2a (q - r)).
        for (;;) {
            const int r = v[k];
            const double s = (g[q] - g[r]) / (2.0 * a * double(q - r));
            if (s > z[k]) {
                ++k;
                v[k] = q;
                z[k] = s;
                z[k + 1] = kInf;
                break;
            }
            --k;  // z[0] = -inf: never below 0
        }
    }
    k = 0;
    for (int i = 0; i < m; ++i) {
        const double p = double(i) + offset;
        while (z[k + 1] < p) ++k;
        const double dp = p - double(v[k]);
        d[i] = a * dp * dp + f[v[k]];
    }
}

// One layer's squared transform to the sample squares along lines of `n` columns, `lines` of
// them, element (line, x) at in[line * lineStride + x * step]; writes out the same way:
//     out(x) = min_c dist(x, square c)^2 + in(c),  dist(x, square c) = max(0, |x - c| - 1/2) / n,
// at the columns' centres x. The nearest point of a square c != x is its edge facing x, so
// out(x) = min(in(x), the parabola transform over the squares' edges read at the centres), an
// edge holding the lower value of the two squares it bounds (an edge term with the square on x's
// side is never below that square's own term, so it changes nothing). For repeat the line is
// padded with `pad` periodic columns on each side and only its middle is kept.
struct LineScratch {
    static constexpr int kBlock = 8;  // lines gathered together when they are strided (the y pass)
    std::vector<double> f, d, z, g, in, out;
    std::vector<int> v;
    void reserve(int len) {
        for (std::vector<double>* b : {&f, &d, &g}) b->resize(size_t(len));
        z.resize(size_t(len) + 1);
        v.resize(size_t(len));
        in.resize(size_t(len) * kBlock);
        out.resize(size_t(len) * kBlock);
    }
};

void transformLines(const double* in, double* out, int n, int lines, size_t lineStride, size_t step, double a,
                    bool repeat, int pad, LineScratch& s) {
    if (!repeat) pad = 0;
    const int len = n + 2 * pad, edges = len - 1;  // edge t lies between columns t and t + 1
    s.reserve(len);
    constexpr int B = LineScratch::kBlock;
    // Lines are copied in blocks of B to and from s.in / s.out (line b's column x at x * B + b), so
    // that strided lines are read and written a cache line at a time.
    for (int l0 = 0; l0 < lines; l0 += B) {
        const int nb = std::min(B, lines - l0);
        for (int x = 0; x < n; ++x)
            for (int b = 0; b < nb; ++b)
                s.in[size_t(x) * B + size_t(b)] = in[size_t(l0 + b) * lineStride + size_t(x) * step];
        for (int b = 0; b < nb; ++b) {
            auto column = [&](int t) { return s.in[size_t(((t - pad) % n + n) % n) * B + size_t(b)]; };
            if (edges > 0) {
                double left = column(0);
                for (int t = 0; t < edges; ++t) {
                    const double right = column(t + 1);
                    s.f[size_t(t)] = std::min(left, right);
                    left = right;
                }
                // Centre of column x + pad is half a column past edge x + pad - 1.
                transform1d(s.f.data(), edges, a, double(pad) - 0.5, n, s.d.data(), s.v.data(), s.z.data(),
                            s.g.data());
            }
            for (int x = 0; x < n; ++x) {
                const double own = s.in[size_t(x) * B + size_t(b)];
                s.out[size_t(x) * B + size_t(b)] = edges > 0 ? std::min(own, s.d[size_t(x)]) : own;
            }
        }
        for (int x = 0; x < n; ++x)
            for (int b = 0; b < nb; ++b)
                out[size_t(l0 + b) * lineStride + size_t(x) * step] = s.out[size_t(x) * B + size_t(b)];
    }
}

// Periodic columns that can matter along an axis of n: those whose square is within the largest
// possible answer, s * w (the column's own floor is that far), and never more than half a period
// (each square's nearest image is within n/2).
int padFor(int n, double reach) {
    const double byReach = std::floor(reach * n + 0.5) + 1.0;
    return int(std::min(byReach, double((n + 1) / 2)));
}

glm::vec3 voxelOf(glm::ivec3 size) {
    return glm::vec3(1.0f / float(size.x), 1.0f / float(size.y), 1.0f / float(size.z));
}

}  // namespace

// [SECTION] the volume -----------------------------------------------------------------------------
glm::ivec3 DistanceVolume::sizeFor(glm::ivec2 map, int layers) {
    glm::ivec3 n(std::max(map.x, 1), std::max(map.y, 1), std::max(layers, 1));
    while ((n.x > kMaxSide || n.y > kMaxSide ||
            size_t(n.x) * size_t(n.y) * size_t(n.z) * sizeof(float) > kMaxBytes) &&
           (n.x > 1 || n.y > 1)) {
        n.x = (n.x + 1) / 2;
        n.y = (n.y + 1) / 2;
    }
    return n;
}

DistanceVolume::DistanceVolume(const HeightMap& map, Wrap wrap, int layers, float heightScale,
                               const WorkControl& control)
    : DistanceVolume(map, wrap, sizeFor({map.width(), map.height()}, layers), heightScale, control) {}

DistanceVolume::DistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale,
                               const WorkControl& control)
    : mSize(size), mHeightScale(heightScale), mWrap(wrap) {
    if (map.empty() || size.x < 1 || size.y < 1 || size.z < 1 || !(heightScale > 0.0f))
        throw std::invalid_argument("DistanceVolume: empty map, empty volume or height scale <= 0");
    const int X = size.x, Y = size.y, L = size.z;
    const size_t columns = size_t(X) * size_t(Y);
    const std::vector<double> m = squareMaxima(map, wrap, X, Y);
    const double lowest = *std::min_element(m.begin(), m.end());
    const double s = double(heightScale);
    const bool repeat = wrap == Wrap::Repeat;
    mCount = columns * size_t(L);
    mDistance.reset(new float[mCount]);

    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> pool;
    std::atomic<int> layersDone{0};
    control.throwIfCancelled();  // the square maxima above cost less than one layer
    for (int t = 0; t < std::min(threads, L); ++t)
        pool.emplace_back([&, t] {
            std::vector<double> f(columns), g(columns);
            LineScratch scratch;
            for (int k = t; k < L; k += threads) {
                if (control.cancelled()) return;  // thrown below, on the calling thread
                control.report(double(layersDone.fetch_add(1, std::memory_order_relaxed)) / double(L));
                const double w = (k + 0.5) / L;
                float* out = mDistance.get() + size_t(k) * columns;
                if (w <= lowest) {  // every column reaches this level: G = 0
                    std::fill(out, out + columns, 0.0f);
                    continue;
                }
                for (size_t c = 0; c < columns; ++c) {
                    const double dz = s * std::max(0.0, w - m[c]);
                    f[c] = dz * dz;
                }
                const double reach = s * w;
                transformLines(f.data(), g.data(), X, Y, size_t(X), 1, 1.0 / (double(X) * X), repeat,
                               padFor(X, reach), scratch);
                transformLines(g.data(), f.data(), Y, X, 1, size_t(X), 1.0 / (double(Y) * Y), repeat,
                               padFor(Y, reach), scratch);
                for (size_t c = 0; c < columns; ++c) out[c] = float(std::sqrt(f[c]));
            }
        });
    for (std::thread& th : pool) th.join();
    control.throwIfCancelled();
    control.report(1.0);
}

glm::vec3 DistanceVolume::voxel() const {
    return voxelOf(mSize);
}

float DistanceVolume::halfDiagonal() const {
    const glm::vec3 v = voxel();
    const double z = double(v.z) * double(mHeightScale);
    return float(0.5 * std::sqrt(double(v.x) * double(v.x) + double(v.y) * double(v.y) + z * z));
}

float DistanceVolume::sampleHalfDiagonal() const {
    const glm::vec3 v = voxel();
    return float(0.5 * std::sqrt(double(v.x) * double(v.x) + double(v.y) * double(v.y)));
}

double DistanceVolume::bruteForce(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale,
                                  glm::dvec3 uvw) {
    const int W = map.width(), H = map.height();
    const double s = double(heightScale), w = uvw.z;
    const double u = uvw.x, v = uvw.y;
    // Sup of h over column (ci, cj)'s square: h at the square's corners, edges' texel-centre
    // crossings and the texel centres inside, from the double-precision reference sampler.
    auto points = [](int c, int columns, int texels) {
        const double lo = double(c) * texels / columns - 0.5, hi = double(c + 1) * texels / columns - 0.5;
        std::vector<double> t{lo, hi};
        for (double n = std::ceil(lo); n <= hi; n += 1.0) t.push_back(n);
        return t;
    };
    const int reach = wrap == Wrap::Repeat
                          ? int(std::ceil(s * std::max(w, 0.0) + std::max(std::abs(u), std::abs(v)))) + 1
                          : 0;
    double best = kInf;
    for (int cj = 0; cj < size.y; ++cj)
        for (int ci = 0; ci < size.x; ++ci) {
            double mc = -kInf;
            for (double tx : points(ci, size.x, W))
                for (double ty : points(cj, size.y, H))
                    mc = std::max(mc, map.sample((tx + 0.5) / W, (ty + 0.5) / H, wrap));
            const double dz = s * std::max(0.0, w - mc);
            for (int ty = -reach; ty <= reach; ++ty)
                for (int tx = -reach; tx <= reach; ++tx) {
                    // Distance from (u, v) to the square [ci, ci + 1] / X x [cj, cj + 1] / Y of this image.
                    const double u0 = double(ci) / size.x + tx, u1 = double(ci + 1) / size.x + tx;
                    const double v0 = double(cj) / size.y + ty, v1 = double(cj + 1) / size.y + ty;
                    const double du = std::max({0.0, u0 - u, u - u1}), dv = std::max({0.0, v0 - v, v - v1});
                    best = std::min(best, du * du + dv * dv + dz * dz);
                }
        }
    return std::sqrt(best);
}

std::shared_ptr<const DistanceVolume> cachedDistanceVolume(const HeightMap& map, Wrap wrap, int layers,
                                                           float heightScale, const WorkControl& control) {
    using Key = std::tuple<uint64_t, int, int, int, int, float>;
    static RecentCache<Key, DistanceVolume> cache;
    return cache.get({map.contentHash(), map.width(), map.height(), int(wrap), layers, heightScale},
                     [&] { return std::make_shared<const DistanceVolume>(map, wrap, layers, heightScale, control); });
}

}  // namespace plab
