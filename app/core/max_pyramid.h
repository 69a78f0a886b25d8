// The max-height pyramid the `maxmip` technique traverses (Tevs, Ihrke & Seidel, I3D 2008) and the
// cone-map builder bounds its search with. Level 0 holds one cell per bilinear patch (the max of its
// four corner texels); level k+1 is the 2x2 max of level k, odd sizes rounded up, down to 1x1.
// Each node also holds the min, built the same way: maxmip answers at once in a flat node (min ==
// max: one plane), and its footprint limit (maxmip_lod_px) stops at a node only where the ray
// reaches the node's min before it leaves it.
// Pure data, GLM + std; built once per (map content, wrap) and cached in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/heightmap.h"
#include "core/work_control.h"

namespace plab {

class MaxPyramid {
public:
    struct Level {
        int width = 0, height = 0;
        // This level's first texel when the levels are laid out one after another, finest first
        // (the GPU's one buffer, app/gl/renderer.cpp; shaders/techniques/maxmip.glsl derives it
        // from the level sizes, which are ceil(cells / 2^k) a side).
        int64_t first = 0;
        std::vector<float> maxHeight;  // row-major
        std::vector<float> minHeight;  // the same layout
        float at(int x, int y) const { return maxHeight[size_t(y) * size_t(width) + size_t(x)]; }
        float minAt(int x, int y) const { return minHeight[size_t(y) * size_t(width) + size_t(x)]; }
    };

    // Cells of level 0 (the same layout as ExactHitSolver's pyramid, core/exact_hit.h):
    //   repeat: W x H, cell i is the patch between texel centres i and (i + 1) mod W;
    //   clamp:  (W + 1) x (H + 1), cell 0 stands for every patch left of the first texel centre,
    //           cell i (1..W-1) for the patch between centres i - 1 and i, cell W for every patch
    //           right of the last centre (h is constant across those outer strips).
    // Throws std::invalid_argument for an empty map, WorkCancelled once `control`'s flag is set
    // (checked every row of level 0); reports the fraction of level 0's rows done.
    MaxPyramid(const HeightMap& map, Wrap wrap, const WorkControl& control = {});

    int levelCount() const { return int(mLevels.size()); }
    const Level& level(int k) const { return mLevels[size_t(k)]; }
    Wrap wrap() const { return mWrap; }
    size_t bytes() const;  // texel storage of every level
    int64_t texelCount() const;  // texels of every level, the flat layout's length

    // Level 0's cell grid rounded up to powers of two: level k is at most max(1, padded >> k) cells
    // a side, and levelCount() - 1 is the log2 of the larger (the GPU reads the levels from one
    // buffer, app/gl/renderer.cpp, so nothing is padded in memory).
    int paddedWidth() const;
    int paddedHeight() const;

private:
    Wrap mWrap;
    std::vector<Level> mLevels;
};

// The two texel indices (along one axis of n texels) at the corners of level-0 cell c, in the
// layout above: repeat: c and c + 1 (mod n); clamp: c - 1 and c, clamped (equal for the outer cells).
// The one rule the pyramid, the exact hit and the cone-map builder share.
inline void cellCorners(int64_t c, int64_t n, Wrap wrap, int64_t& i0, int64_t& i1) {
    if (wrap == Wrap::Repeat) {
        i0 = c;
        i1 = c + 1 == n ? 0 : c + 1;
    } else {
        i0 = c - 1 < 0 ? 0 : c - 1;
        i1 = c < n - 1 ? c : n - 1;
    }
}

// The width of the 2D texture that holds the flat array (the same order) in the structures-2D
// variant (GLSL ES: no buffer textures): texel i at (i % width, i / width). 2048 is GLSL ES 3.00's
// least MAX_TEXTURE_SIZE. shaders/common/structures.glsl's PLAB_PYRAMID_ROW_TEXELS (a test checks).
inline constexpr int kPyramidRowTexels = 2048;

// The flat array the GPU reads: each node's (max, min), level 0 first, each level row-major, one
// level after another (texelCount() pairs). What the renderer uploads and plab export --data writes.
std::vector<float> flatMaxMinTexels(const MaxPyramid& pyramid);

// Cached by (map.contentHash(), size, wrap): reopening a preset reuses the built pyramid. A
// cancelled build throws WorkCancelled and caches nothing.
std::shared_ptr<const MaxPyramid> cachedMaxPyramid(const HeightMap& map, Wrap wrap, const WorkControl& control = {});

}  // namespace plab
