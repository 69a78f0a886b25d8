// The distance volume `distance` sphere-traces (Donnelly, GPU Gems 2 ch. 8), at the height map's
// own xy resolution: voxel (i, j, k) of X x Y x L sits at uv ((i + .5)/X, (j + .5)/Y), which for
// X = W, Y = H (every map up to the caps below) is texel (i, j)'s centre, and at height level
// w_k = (k + .5)/L (z = s * (w - r)). Lengths are uv units of texture space for the height scale s
// it was built for (x: one texel is 1/W, y: 1/H, z: s per level). Pure core; cached by (content,
// wrap, layers, s).
//
// What a voxel holds. Let each voxel column c own the sample square Q_c = [i/X, (i+1)/X] x
// [j/Y, (j+1)/Y] (texel (i, j)'s Voronoi square when X = W) and m(c) = sup of the bilinear h over
// Q_c (exact: on each piece of Q_c between texel centres h is bilinear, so the sup is the largest h
// at the grid of Q_c's edges and the texel centres inside it). The "dilated" solid
// S' = union_c Q_c x {w' <= m(c)} contains the solid S = {w' <= h} (z = s * (w' - r)), and the voxel
// at p holds the exact Euclidean distance from p to S':
//     G(p) = sqrt( min_c dist(p_xy, Q_c)^2 + f_k(c) ),   f_k(c) = (s * max(0, w_k - m(c)))^2,
// the min over every column c (and, for repeat, its periodic images). z is exact per layer; only xy
// is sampled. It is a distance transform of the sampled function f_k, computed per layer with
// Felzenszwalb & Huttenlocher's lower envelope of parabolas along x, then along y ("Distance
// Transforms of Sampled Functions", Theory of Computing 8, 2012): dist(p_xy, Q_c) is separable,
// and along one axis the nearest point of a square c != p is its edge facing p, so each 1D pass is
// the lower of p's own value and their transform over the squares' edges (an edge holding the
// lower f of its two squares) read at the centres. G >= 0.
//
// Why trilinear(G) - offset() is a lower bound on the distance D(p) from p to the solid, everywhere.
// Write hd = 0.5 * sqrt(1/X^2 + 1/Y^2 + (s/L)^2) (a voxel's half diagonal) and delta =
// 0.5 * sqrt(1/X^2 + 1/Y^2) (a sample square's).
//  1. At a voxel centre, G = dist(p, S') <= dist(p, S) = D(p), as S is inside S'. For clamp the
//     solid extends beyond [0, 1]^2 with the edge heights, but the nearest solid point of a p over
//     the texel centres' box can be taken in that box (projecting onto it keeps a solid point solid
//     and shortens every distance to p), which the squares cover.
//  2. Between voxel centres: dist(., S') is 1-Lipschitz and <= D everywhere (as in 1.). Trilinear
//     weights w_i at the corners x_i of p's cell give sum_i w_i (G(x_i) - hd) <= dist(p, S') +
//     sum_i w_i |p - x_i| - hd <= dist(p, S') <= D(p), as sum_i w_i |p - x_i| <=
//     sqrt(sum_i w_i |p - x_i|^2) = sqrt(sum_axes t (1 - t) e^2) <= hd (Jensen; t the fraction
//     along an axis, e the voxel's extent). Outside the centres' range GL clamps to the edge
//     voxels: for u, v under clamp that is the value at the point projected onto the centres' box,
//     whose D is no larger (as in 1.); above the top layer, the value at the point below, whose D
//     is no larger (the solid is closed downwards); below the lowest layer, G <= s * w_0 = s / (2L)
//     <= hd there, so the value is <= 0. So trilinear(G) - offset() <= D, offset() = hd.
//     (The volume used to subtract hd and clamp each voxel at 0. That is not a bound: in 1D with
//     voxels 1 apart, D(x) = |x - 0.25|, the clamped voxels 0 and 0.25 interpolate to 1/16 at
//     x = 0.25 where D = 0. Here nothing is clamped: G itself is >= 0 and the offset stays out.)
//  3. Not loose: m(c) is attained in Q_c, so every point of S' lies within a square's diagonal
//     2 delta of a point of S: D(p) - 2 delta <= G(p) <= D(p) at voxel centres
//     (tests/core/safe_techniques_test.cpp checks both sides against a finer independent bound).
//
// Size: X x Y = W x H, halved in both (rounding up) while a side exceeds kMaxSide (GL 4.5's least
// GL_MAX_3D_TEXTURE_SIZE) or the floats exceed kMaxBytes; with fewer columns than texels the same
// squares and sup hold with X, Y in place of W, H. Build: O(X * Y * L), layers split over hardware
// threads.
//
// Height scale: distances depend on s. The renderer builds for the preset's s at load (cached, so
// reopening is free) and, when only s changes (a slider), rescales by min(1, s / sBuilt), which is
// still a lower bound (stretching z by s / sBuilt shrinks no distance by more than that factor):
// always safe, never passes through the relief, only slower when s shrinks.
#pragma once

#include <cstddef>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <span>

#include "core/heightmap.h"
#include "core/work_control.h"

namespace plab {

class DistanceVolume {
public:
    static constexpr int kMaxSide = 2048;
    static constexpr size_t kMaxBytes = size_t(128) << 20;

    // The voxels for a map of `map` texels and `layers` height layers (see "Size" above).
    static glm::ivec3 sizeFor(glm::ivec2 map, int layers);

    // layers >= 1, heightScale s > 0 (uv units); the size is sizeFor(map size, layers). Throws
    // WorkCancelled once `control`'s flag is set (every build thread checks it before each layer);
    // reports the fraction of layers done.
    DistanceVolume(const HeightMap& map, Wrap wrap, int layers, float heightScale, const WorkControl& control = {});
    // Any voxel grid (each axis >= 1): tests, and maps beyond the caps.
    DistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale,
                   const WorkControl& control = {});

    glm::ivec3 size() const { return mSize; }
    int layers() const { return mSize.z; }
    float heightScale() const { return mHeightScale; }
    Wrap wrap() const { return mWrap; }
    glm::vec3 voxel() const;                         // voxel extent (u, v, height level)
    float halfDiagonal() const;                      // hd, in uv units at heightScale()
    float sampleHalfDiagonal() const;                // delta: half the diagonal of a column's sample square
    float offset() const { return halfDiagonal(); }  // trilinear(G) - offset() <= D
    float at(int i, int j, int k) const {
        return mDistance[(size_t(k) * size_t(mSize.y) + size_t(j)) * size_t(mSize.x) + size_t(i)];
    }
    std::span<const float> distances() const { return {mDistance.get(), mCount}; }  // x fastest, then y, z
    size_t bytes() const { return mCount * sizeof(float); }

    // dist(p, S') by brute force at any point p = uvw (u, v, height level w), not only at voxel
    // centres (where it is G, what the voxel holds): the min over every sample square of a `size`
    // grid and every periodic image within reach, m(c) from HeightMap::sample; O(X * Y) per point
    // (tests).
    static double bruteForce(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale,
                             glm::dvec3 uvw);

private:
    glm::ivec3 mSize{0};
    float mHeightScale = 0.0f;
    Wrap mWrap = Wrap::Repeat;
    // Not value-initialised: the build threads write every voxel, and first touch the pages they
    // write (a zero-fill beforehand cost ~0.2 s of page faults at 1024^2 x 32 on the 2-core machine).
    std::unique_ptr<float[]> mDistance;
    size_t mCount = 0;
};

// A cancelled build throws WorkCancelled and caches nothing.
std::shared_ptr<const DistanceVolume> cachedDistanceVolume(const HeightMap& map, Wrap wrap, int layers,
                                                           float heightScale, const WorkControl& control = {});

}  // namespace plab
