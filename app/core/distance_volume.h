// The distance volume `distance` sphere-traces (Donnelly, GPU Gems 2 ch. 8): voxel (i, j, k) of
// X x Y x Z sits at uv ((i + .5)/X, (j + .5)/Y) and height level w = (k + .5)/Z (z = s * (w - r))
// and holds, in uv units of texture space for the height scale s it was built for, a lower bound on
// the distance from that point to the solid {z <= s * (h - r)} less the voxel's half diagonal
// (clamped at 0). The half diagonal makes trilinear filtering conservative: the distance d is
// 1-Lipschitz, so sum_i w_i (d_i - hd) <= d(p) + sum_i w_i |p - x_i| - hd <= d(p) (the weighted
// sum of corner distances is at most hd, by Jensen). Pure core; cached by (content, wrap, size, s).
//
// The lower bound per voxel is exact over the max pyramid's cells: min over cells K of
// sqrt(dist_uv(p, K)^2 + s^2 * max(0, w - maxh(K))^2), each cell standing in for its bilinear patch
// by the patch's max (never more than the true distance). Built by best-first branch and bound over
// the pyramid (a node's bound uses its box and max), so brute force over every cell gives the same.
//
// Height scale: distances depend on s. The renderer builds for the preset's s at load (cached, so
// reopening is free) and, when only s changes (a slider), rescales by min(1, s / sBuilt), which is
// still a lower bound (stretching z by s / sBuilt shrinks no distance by more than that factor):
// always safe, never passes through the relief, only slower when s shrinks. A rebuild needs the
// whole volume again (seconds at large sizes), too slow for a slider drag on the render thread.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "core/heightmap.h"
#include "core/max_pyramid.h"

namespace plab {

class DistanceVolume {
public:
    // size: voxels per axis (each >= 1); heightScale s > 0 (uv units).
    DistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale, const MaxPyramid& pyramid);

    glm::ivec3 size() const { return mSize; }
    float heightScale() const { return mHeightScale; }
    Wrap wrap() const { return mWrap; }
    glm::vec3 voxel() const;     // voxel extent (u, v, height level)
    float halfDiagonal() const;  // in uv units at heightScale()
    float at(int i, int j, int k) const {
        return mDistance[(size_t(k) * size_t(mSize.y) + size_t(j)) * size_t(mSize.x) + size_t(i)];
    }
    const std::vector<float>& distances() const { return mDistance; }  // x fastest, then y, then z
    size_t bytes() const { return mDistance.size() * sizeof(float); }

    // The unshifted lower bound at voxel (i, j, k) by brute force over every cell (tests).
    static double bruteForceBound(const HeightMap& map, Wrap wrap, glm::ivec3 size, float heightScale, int i, int j,
                                  int k);

private:
    glm::ivec3 mSize{0};
    float mHeightScale = 0.0f;
    Wrap mWrap = Wrap::Repeat;
    std::vector<float> mDistance;
};

std::shared_ptr<const DistanceVolume> cachedDistanceVolume(const HeightMap& map, Wrap wrap, glm::ivec3 size,
                                                           float heightScale);

}  // namespace plab
