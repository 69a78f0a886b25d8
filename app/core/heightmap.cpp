// HeightMap: wrapping, double-precision bilinear sampling between texel centres, content hash.
#include "core/heightmap.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <tuple>

#include "core/recent_cache.h"

namespace plab {

const char* wrapName(Wrap wrap) { return wrap == Wrap::Repeat ? "repeat" : "clamp"; }

std::optional<Wrap> wrapFromName(std::string_view name) {
    if (name == "repeat") return Wrap::Repeat;
    if (name == "clamp") return Wrap::Clamp;
    return std::nullopt;
}

HeightMap::HeightMap(int width, int height, std::vector<float> texels)
    : mWidth(width), mHeight(height), mTexels(std::move(texels)) {
    if (width <= 0 || height <= 0 || mTexels.size() != size_t(width) * size_t(height))
        throw std::invalid_argument("HeightMap: texel count does not match width x height");
}

static int64_t wrapIndex(int64_t i, int64_t n, Wrap wrap) {
    if (wrap == Wrap::Clamp) return i < 0 ? 0 : (i >= n ? n - 1 : i);
    int64_t r = i % n;
    return r < 0 ? r + n : r;
}

float HeightMap::texel(int64_t i, int64_t j, Wrap wrap) const {
    return mTexels[size_t(wrapIndex(j, mHeight, wrap) * mWidth + wrapIndex(i, mWidth, wrap))];
}

double HeightMap::sample(double u, double v, Wrap wrap) const {
    const double x = u * mWidth - 0.5;
    const double y = v * mHeight - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const auto i = int64_t(fx), j = int64_t(fy);
    const double h00 = texel(i, j, wrap), h10 = texel(i + 1, j, wrap);
    const double h01 = texel(i, j + 1, wrap), h11 = texel(i + 1, j + 1, wrap);
    return (h00 * (1 - ax) + h10 * ax) * (1 - ay) + (h01 * (1 - ax) + h11 * ax) * ay;
}

uint64_t HeightMap::contentHash() const {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* p, size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
    };
    mix(&mWidth, sizeof mWidth);
    mix(&mHeight, sizeof mHeight);
    mix(mTexels.data(), mTexels.size() * sizeof(float));
    return h;
}

std::vector<HeightMap> heightMipChain(const HeightMap& map) {
    std::vector<HeightMap> chain;
    const HeightMap* fine = &map;
    while (fine->width() > 1 || fine->height() > 1) {
        const int w = std::max(1, fine->width() / 2), h = std::max(1, fine->height() / 2);
        std::vector<float> t(size_t(w) * size_t(h));
        const int fw = fine->width(), fh = fine->height();
        const std::vector<float>& f = fine->texels();
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const int i0 = std::min(2 * i, fw - 1), i1 = std::min(2 * i + 1, fw - 1);
                const int j0 = std::min(2 * j, fh - 1), j1 = std::min(2 * j + 1, fh - 1);
                t[size_t(j) * size_t(w) + size_t(i)] =
                    0.25f * (f[size_t(j0) * size_t(fw) + size_t(i0)] + f[size_t(j0) * size_t(fw) + size_t(i1)] +
                             f[size_t(j1) * size_t(fw) + size_t(i0)] + f[size_t(j1) * size_t(fw) + size_t(i1)]);
            }
        chain.emplace_back(w, h, std::move(t));
        fine = &chain.back();
    }
    return chain;
}

std::shared_ptr<const std::vector<HeightMap>> cachedHeightMips(const HeightMap& map) {
    using Key = std::tuple<uint64_t, int, int>;
    static RecentCache<Key, std::vector<HeightMap>> cache;
    return cache.get({map.contentHash(), map.width(), map.height()},
                     [&] { return std::make_shared<const std::vector<HeightMap>>(heightMipChain(map)); });
}

}  // namespace plab
