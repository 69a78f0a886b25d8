// The height field h(u, v) of docs/design.md "Units and spaces": W x H texels in [0, 1], texel (i, j) is
// column i, row j (row 0 = the file's top row, v grows down), centred at ((i + .5)/W, (j + .5)/H),
// bilinear between texel centres, wrapped by `repeat` or clamped like GL_CLAMP_TO_EDGE.
// Pure data + sampling; no file or GL access.
#pragma once

#include <cstdint>
#include <string_view>
#include <optional>
#include <memory>
#include <vector>

namespace plab {

enum class Wrap : uint8_t { Repeat, Clamp };
const char* wrapName(Wrap wrap);
std::optional<Wrap> wrapFromName(std::string_view name);

class HeightMap {
public:
    HeightMap() = default;
    // `texels` is row-major, width * height values in [0, 1].
    HeightMap(int width, int height, std::vector<float> texels);

    int width() const { return mWidth; }
    int height() const { return mHeight; }
    bool empty() const { return mTexels.empty(); }
    const std::vector<float>& texels() const { return mTexels; }
    std::vector<float>& texels() { return mTexels; }

    // Texel (i, j) with the indices wrapped (repeat) or clamped (clamp); any int is valid.
    float texel(int64_t i, int64_t j, Wrap wrap) const;
    // h(u, v) in double precision: the reference the exact hit and the tests use.
    double sample(double u, double v, Wrap wrap) const;
    // FNV-1a over size and texel bits: the cache key of derived structures.
    uint64_t contentHash() const;

private:
    int mWidth = 0;
    int mHeight = 0;
    std::vector<float> mTexels;
};

// The height map's box-filtered mip chain, levels 1 .. n (level 0 is the map): level k + 1 is
// max(1, floor(w / 2)) x max(1, floor(h / 2)) texels (GL's mip sizes), each the mean of the 2 x 2
// texels (2i, 2j) .. (2i + 1, 2j + 1) of level k (a side of 1 repeats its texel), down to 1 x 1.
// What `filter_reads` reads (the GPU as the texture's levels, the CPU twin trilinearly); cached
// by content.
std::vector<HeightMap> heightMipChain(const HeightMap& map);
std::shared_ptr<const std::vector<HeightMap>> cachedHeightMips(const HeightMap& map);

}  // namespace plab
