// Distance volume build (see distance_volume.h): per column the sup of the bilinear height over its
// sample square, then per layer an exact 2D Euclidean distance transform to the squares of the
// sampled function f_k, separably (x, then y) with the 1D lower envelope of parabolas of
// Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing 8
// (2012), written here from the paper's algorithm, over the squares' centres and edges. Repeat
// wrap transforms a line padded periodically on both sides. Layers are split over hardware threads.
#include "core/distance_volume.h"

#include <algorithm>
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

// h along texel row `row` at texel-centre coordinate x (linear between texel centres; wrap as given).
double rowAt(const HeightMap& map, Wrap wrap, int64_t row, double x) {
    const double f = std::floor(x);
    const int64_t i = int64_t(f);
    const double a = x - f;
    const double h0 = map.texel(i, row, wrap), h1 = map.texel(i + 1, row, wrap);
    return h0 + (h1 - h0) * a;
}

// m(c) for every column, row-major X x Y: the largest bilinear h over the product of the x and y
// points of c's square (h is bilinear on each piece between them, so its sup is at one of them).
std::vector<double> squareMaxima(const HeightMap& map, Wrap wrap, int X, int Y) {
    const Breaks bx = breaksOf(map.width(), X), by = breaksOf(map.height(), Y);
    std::vector<double> m(size_t(X) * size_t(Y), -kInf);
    std::vector<double> line(bx.t.size()), colMax(static_cast<size_t>(X));
    for (size_t q = 0; q < by.t.size(); ++q) {
        const double y = by.t[q], fy = std::floor(y), b = y - fy;
        const int64_t r = int64_t(fy);
        for (size_t p = 0; p < bx.t.size(); ++p) {
            const double h0 = rowAt(map, wrap, r, bx.t[p]);
            line[p] = b > 0.0 ? h0 + (rowAt(map, wrap, r + 1, bx.t[p]) - h0) * b : h0;
        }
        for (int i = 0; i < X; ++i)
            colMax[size_t(i)] = *std::max_element(line.begin() + bx.first[size_t(i)],
                                                  line.begin() + bx.first[size_t(i) + 1] + 1);
        // Point q belongs to the columns whose y span holds it (one, or two at a shared end).
        for (int j = 0; j < Y; ++j) {
            if (int(q) < by.first[size_t(j)] || int(q) > by.first[size_t(j) + 1]) continue;
            double* row = m.data() + size_t(j) * size_t(X);
            for (int i = 0; i < X; ++i) row[i] = std::max(row[i], colMax[size_t(i)]);
        }
    }
    return m;
}

// [SECTION] the 1D transform --------------------------------------------------------------------
// Felzenszwalb & Huttenlocher 2012, their algorithm DT(f): d(p) = min_q a (p - q)^2 + f(q) over
// q = 0 .. n-1, for finite f, by the lower envelope of the parabolas rooted at (q, f(q)): v holds
// the envelope's parabolas, z the boundaries between them (n + 1 entries). `a` weighs the squared
// index distance into uv units ((1 / columns)^2). O(n).
void transform1d(const double* f, int n, double a, double* d, int* v, double* z) {
    int k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    for (int q = 1; q < n; ++q) {
        const double fq = f[q] + a * double(q) * double(q);
        double s;
        for (;;) {
            const int r = v[k];
            s = (fq - (f[r] + a * double(r) * double(r))) / (2.0 * a * double(q - r));
            if (s > z[k]) break;
            --k;  // z[0] = -inf: never below 0
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kInf;
    }
    k = 0;
    for (int p = 0; p < n; ++p) {
        while (z[k + 1] < double(p)) ++k;
        const double dp = double(p - v[k]);
        d[p] = a * dp * dp + f[v[k]];
    }
}

// One layer's squared transform to the sample squares along lines of `n` columns, `lines` of
// them, element (line, x) at in[line * lineStride + x * step]; writes out the same way:
//     out(x) = min_c dist(x, square c)^2 + in(c),  dist(x, square c) = max(0, |x - c| - 1/2) / n,
// at the columns' centres x. The nearest point of square c != x is its edge facing x, so this is
// the parabola transform over the half-spaced points {centres, edges}, an edge holding the lower
// value of the two squares it bounds, read back at the centres. For repeat the line is padded with
// `pad` periodic columns on each side and only its middle is kept.
struct LineScratch {
    std::vector<double> f, d, z;
    std::vector<int> v;
    void reserve(int n) {
        f.resize(size_t(n));
        d.resize(size_t(n));
        z.resize(size_t(n) + 1);
        v.resize(size_t(n));
    }
};

void transformLines(const double* in, double* out, int n, int lines, size_t lineStride, size_t step, double a,
                    bool repeat, int pad, LineScratch& s) {
    if (!repeat) pad = 0;
    const int len = n + 2 * pad, points = 2 * len - 1;  // centre t at 2t, the edge after it at 2t + 1
    s.reserve(points);
    const double half = a / 4.0;  // points are half a column apart
    for (int l = 0; l < lines; ++l) {
        const double* src = in + size_t(l) * lineStride;
        for (int t = 0; t < len; ++t) {
            const int x = ((t - pad) % n + n) % n;
            s.f[size_t(2 * t)] = src[size_t(x) * step];
            if (t > 0) s.f[size_t(2 * t - 1)] = std::min(s.f[size_t(2 * t - 2)], s.f[size_t(2 * t)]);
        }
        transform1d(s.f.data(), points, half, s.d.data(), s.v.data(), s.z.data());
        double* dst = out + size_t(l) * lineStride;
        for (int x = 0; x < n; ++x) dst[size_t(x) * step] = s.d[size_t(2 * (x + pad))];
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

DistanceVolume::DistanceVolume(const HeightMap& map, Wrap wrap, int layers, float heightScale)
    : DistanceVolume(map, wrap, sizeFor({map.width(), map.height()}, layers), heightScale) {}

DistanceVolume::DistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale)
    : mSize(size), mHeightScale(heightScale), mWrap(wrap) {
    if (map.empty() || size.x < 1 || size.y < 1 || size.z < 1 || !(heightScale > 0.0f))
        throw std::invalid_argument("DistanceVolume: empty map, empty volume or height scale <= 0");
    const int X = size.x, Y = size.y, L = size.z;
    const size_t columns = size_t(X) * size_t(Y);
    const std::vector<double> m = squareMaxima(map, wrap, X, Y);
    const double lowest = *std::min_element(m.begin(), m.end());
    const double s = double(heightScale);
    const bool repeat = wrap == Wrap::Repeat;
    mDistance.assign(columns * size_t(L), 0.0f);

    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min(threads, L); ++t)
        pool.emplace_back([&, t] {
            std::vector<double> f(columns), g(columns);
            LineScratch scratch;
            for (int k = t; k < L; k += threads) {
                const double w = (k + 0.5) / L;
                float* out = mDistance.data() + size_t(k) * columns;
                if (w <= lowest) continue;  // every column reaches this level: G = 0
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
                                                           float heightScale) {
    using Key = std::tuple<uint64_t, int, int, int, int, float>;
    static RecentCache<Key, DistanceVolume> cache;
    return cache.get({map.contentHash(), map.width(), map.height(), int(wrap), layers, heightScale},
                     [&] { return std::make_shared<const DistanceVolume>(map, wrap, layers, heightScale); });
}

}  // namespace plab
