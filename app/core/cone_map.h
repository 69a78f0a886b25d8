// The relaxed cone map `cone` steps with (Policarpo & Oliveira, GPU Gems 3 ch. 18), built on the
// CPU at load, one ratio per bilinear patch cell (the max pyramid's level-0 layout), made
// conservative for bilinear filtering by construction rather than sampled at texel centres.
// Pure core (GLM + std); cached in memory by (map content, wrap).
//
// What a ratio guarantees. The ratio c of cell P (uv of radius per unit of h) is such that for any
// apex a in the closed patch P, the cone {(q, h): |q - a| <= c * (h - h(a))} contains no point X
// of the relief where a ray leaving a's vertical axis could exit the solid: at an exit X the ray
// passes from below to above the relief while descending, so h falls along the ray's horizontal
// direction (X - a) there. Hence a descending ray that starts anywhere on a's axis above the
// relief and stops where it leaves the cone never enters and then leaves the solid within the
// step (the relaxed-cone property: it may end inside the first solid it meets, never beyond it).
// The original maps evaluate that at texel centres and filter bilinearly, which is not valid in
// between (Ban, Valasek & Szirmay-Kalos, EGSR 2024); here the bound holds over the whole patch,
// so the shader fetches the cell's value unfiltered at any point of the patch.
//
// How. c(P) = min over cells K that may hold such an exit of a lower bound on |X - a| / (h(X) -
// h(a)) over a in P, X in K: the largest of dist(P, K) / (maxh(K) - minh(P)); 1 / Lip, with Lip
// the largest gradient norm over the cells the segment a..X can cross (the block of cells from P
// to K, taken as the hull over a cover of it by pyramid nodes, so somewhat larger; the global Lip
// bounds it too); and 1 / spread, the spread (diameter) of the gradients over that cover: along the segment h rises by the integral of grad h . (X - a), at an exit
// grad h . (X - a) < 0, so the rise is below |X - a| times the spread (a plane has no exit). K is
// skipped when maxh(K) <= minh(P) (never above an apex) or when grad h . (X - a) >= 0 is certified
// over K and every direction from P (interval arithmetic on the patch's gradient box, scaled to
// max-norm 1 and rounded outward): no exit can lie there. Ratios are capped at kConeRatioMax.
// Accelerated construction: per apex cell, a depth-first branch and bound over the max pyramid's
// nodes of the tiles a cone can reach, cheapest child first, started from the bound of the cell
// that limited its row neighbour. A node's bound is the leaf bound over the node's exit-capable
// cells (flat patches hold no exit): their max height, the node's uv box, the hull of their
// gradient directions, the gradient terms over the block from P to the node (near the apex), so
// whole regions sloping towards the apex, or lying too low or too far, are dropped at once. The
// search stops proving near-ties at a 2% slack (kConeSearchSlack): each ratio lies within 2%
// below the brute-force minimum of the same bound, never above it (tested).
// Measured (tests/bench/structures_bench.cpp, idle 2-core machine, two threads): see README.md
// "Structures": 512^2 in 0.02 to 0.67 s for every built-in generator at its defaults, 0.96 s for
// the slowest relief found (one hemisphere filling the tile), within the 2 s budget of issue 4.
// The builder's scratch is about 100 bytes a cell, freed after the build.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/heightmap.h"
#include "core/max_pyramid.h"
#include "core/work_control.h"

namespace plab {

// Cone ratio cap, uv per unit of h: a cone one tile wide at full height.
inline constexpr float kConeRatioMax = 1.0f;

// The builder returns each cell's minimum bound to within this relative slack (never above it):
// minimum / (1 + slack) <= ratio <= minimum (see ConeMap::bruteForce).
inline constexpr double kConeSearchSlack = 0.02;

class ConeMap {
public:
    // Throws WorkCancelled once `control`'s flag is set (every build thread checks it before each
    // row of cells, so a cancelled build ends within one row); reports the fraction of rows done.
    ConeMap(const HeightMap& map, Wrap wrap, const MaxPyramid& pyramid, const WorkControl& control = {});
    int width() const { return mWidth; }   // cells, as MaxPyramid level 0
    int height() const { return mHeight; }
    float at(int cx, int cy) const { return mRatio[size_t(cy) * size_t(mWidth) + size_t(cx)]; }
    const std::vector<float>& ratios() const { return mRatio; }
    size_t bytes() const { return mRatio.size() * sizeof(float); }

    // Brute force for tests: every apex cell against every target cell of the tiles a cone can
    // reach, with exactly the builder's per-cell bound (no pyramid pruning): the exact minimum,
    // capped at kConeRatioMax, that the builder meets to within kConeSearchSlack.
    static std::vector<float> bruteForce(const HeightMap& map, Wrap wrap);

private:
    int mWidth = 0, mHeight = 0;
    std::vector<float> mRatio;
};

// Cached by (map content, wrap); a cancelled build (pyramid or cone map) throws WorkCancelled and
// caches nothing.
std::shared_ptr<const ConeMap> cachedConeMap(const HeightMap& map, Wrap wrap, const WorkControl& control = {});

}  // namespace plab
