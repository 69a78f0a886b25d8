// Max- and min-height pyramid build (see max_pyramid.h) and its in-memory cache.
#include "core/max_pyramid.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include "core/recent_cache.h"

namespace plab {

MaxPyramid::MaxPyramid(const HeightMap& map, Wrap wrap, const WorkControl& control) : mWrap(wrap) {
    if (map.empty()) throw std::invalid_argument("MaxPyramid: empty height map");
    const int W = map.width(), H = map.height();
    const bool repeat = wrap == Wrap::Repeat;
    Level finest;
    finest.width = repeat ? W : W + 1;
    finest.height = repeat ? H : H + 1;
    finest.maxHeight.resize(size_t(finest.width) * size_t(finest.height));
    finest.minHeight.resize(finest.maxHeight.size());
    auto corners = [wrap](int c, int n, int& i0, int& i1) {
        int64_t a, b;
        cellCorners(c, n, wrap, a, b);
        i0 = int(a), i1 = int(b);
    };
    const std::vector<float>& t = map.texels();
    for (int cy = 0; cy < finest.height; ++cy) {
        control.throwIfCancelled();
        control.report(double(cy) / double(finest.height));
        int j0, j1;
        corners(cy, H, j0, j1);
        for (int cx = 0; cx < finest.width; ++cx) {
            int i0, i1;
            corners(cx, W, i0, i1);
            // A bilinear patch lies between its corners' min and max (a convex combination of them).
            const float a = t[size_t(j0) * size_t(W) + size_t(i0)], b = t[size_t(j0) * size_t(W) + size_t(i1)];
            const float c = t[size_t(j1) * size_t(W) + size_t(i0)], d = t[size_t(j1) * size_t(W) + size_t(i1)];
            const size_t i = size_t(cy) * size_t(finest.width) + size_t(cx);
            finest.maxHeight[i] = std::max(std::max(a, b), std::max(c, d));
            finest.minHeight[i] = std::min(std::min(a, b), std::min(c, d));
        }
    }
    mLevels.push_back(std::move(finest));
    while (mLevels.back().width > 1 || mLevels.back().height > 1) {
        const Level& fine = mLevels.back();
        Level coarse;
        coarse.width = (fine.width + 1) / 2;
        coarse.height = (fine.height + 1) / 2;
        coarse.first = fine.first + int64_t(fine.maxHeight.size());
        coarse.maxHeight.assign(size_t(coarse.width) * size_t(coarse.height), 0.0f);
        coarse.minHeight.assign(coarse.maxHeight.size(), 1.0f);
        for (int y = 0; y < fine.height; ++y)
            for (int x = 0; x < fine.width; ++x) {
                const size_t i = size_t(y / 2) * size_t(coarse.width) + size_t(x / 2);
                coarse.maxHeight[i] = std::max(coarse.maxHeight[i], fine.at(x, y));
                coarse.minHeight[i] = std::min(coarse.minHeight[i], fine.minAt(x, y));
            }
        mLevels.push_back(std::move(coarse));
    }
    control.report(1.0);
}

int64_t MaxPyramid::texelCount() const {
    const Level& root = mLevels.back();
    return root.first + int64_t(root.maxHeight.size());
}

size_t MaxPyramid::bytes() const {
    size_t n = 0;
    for (const Level& l : mLevels) n += (l.maxHeight.size() + l.minHeight.size()) * sizeof(float);
    return n;
}

namespace {
int nextPowerOfTwo(int n) {
    int p = 1;
    while (p < n) p *= 2;
    return p;
}
}  // namespace

int MaxPyramid::paddedWidth() const { return nextPowerOfTwo(mLevels.front().width); }
int MaxPyramid::paddedHeight() const { return nextPowerOfTwo(mLevels.front().height); }

std::shared_ptr<const MaxPyramid> cachedMaxPyramid(const HeightMap& map, Wrap wrap, const WorkControl& control) {
    using Key = std::tuple<uint64_t, int, int, int>;
    static RecentCache<Key, MaxPyramid> cache;
    return cache.get({map.contentHash(), map.width(), map.height(), int(wrap)},
                     [&] { return std::make_shared<const MaxPyramid>(map, wrap, control); });
}

std::vector<float> flatMaxMinTexels(const MaxPyramid& pyramid) {
    std::vector<float> texels;
    texels.reserve(size_t(pyramid.texelCount()) * 2);
    for (int k = 0; k < pyramid.levelCount(); ++k) {
        const MaxPyramid::Level& l = pyramid.level(k);
        for (size_t i = 0; i < l.maxHeight.size(); ++i) {
            texels.push_back(l.maxHeight[i]);
            texels.push_back(l.minHeight[i]);
        }
    }
    return texels;
}

}  // namespace plab
