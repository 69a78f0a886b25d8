// The exact hit B of docs/design.md "Units and spaces", in double precision: the first point,
// coming from the eye, where the ray p(z) = (To + z * E.xy / E.z, z) meets the relief
// z = s * (h(u, v) - r), h bilinear between texel centres. Walks the bilinear patches the ray
// crosses (2D DDA in patch-relative coordinates), solves each patch's quadratic along the ray
// exactly (Ramsey, Potter & Hansen, JGT 2004), and skips empty space with a max-height pyramid.
// Stops at a documented work budget.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/heightmap.h"
#include "core/max_pyramid.h"

namespace plab {

enum class ExactStatus {
    Hit,            // B found
    NotFrontFacing, // E.z <= 0, zero or non-finite E, or non-finite input: B undefined
    BudgetReached,  // the work budget ran out before B: B unknown
};

struct ExactHit {
    ExactStatus status = ExactStatus::NotFrontFacing;
    glm::dvec2 uv{0.0};   // unwrapped uv of B (only for Hit)
    double z = 0.0;       // height of B on the ray, in [-s*r, s*(1 - r)]
    int64_t work = 0;     // patch tests + pyramid nodes visited
    bool found() const { return status == ExactStatus::Hit; }
};

struct ExactHitOptions {
    // Most patch tests + pyramid node visits before giving up (BudgetReached).
    // One unit of work is one visit of a pyramid node (level >= 1) or one exact patch test
    // (level 0); ExactHit::work reports the units spent and never exceeds the budget, so a ray
    // needing exactly `workBudget` units still succeeds, and a budget <= 0 answers BudgetReached
    // for every ray that needs a walk (s == 0 needs none). Each unit is O(1) time, so the budget
    // bounds the time per ray (measured: ~100 units, ~2.5 us, per ray at E.z = 1e-3, s = 0.05 on a
    // smooth 1024^2 map; where nothing can be skipped, about 2 units per crossed patch).
    // BudgetReached is also the answer, with work = 0, for a ray that would cross more than 2^52
    // patches along an axis (|E.xy / E.z| * s * size > 2^52): its patch indices would leave the
    // range where double holds them exactly, and no budget reaches that far anyway.
    int64_t workBudget = int64_t(1) << 26;
};

class ExactHitSolver {
public:
    // Builds the max-height pyramid of `map` (its finest level holds the max of each bilinear
    // patch's four corners). The map must outlive the solver and must not be empty
    // (std::invalid_argument otherwise). Texels are assumed in [0, 1] as HeightMap documents.
    ExactHitSolver(const HeightMap& map, Wrap wrap);

    // B for the fragment at To (uv) with texture-space eye vector E (normalised inside; E.z > 0
    // required), height scale s >= 0 and reference plane r in [0, 1]. s == 0 gives B = To.
    // s and r are clamped to kHeightScaleRange / kReferencePlaneRange (core/limits.h); a
    // non-finite To, E, s or r gives NotFrontFacing. Thread-safe (const, no mutable state).
    ExactHit intersect(glm::dvec2 To, glm::dvec3 eyeTS, double heightScale, double referencePlane,
                       const ExactHitOptions& options = {}) const;

    const HeightMap& map() const { return *mMap; }
    Wrap wrap() const { return mWrap; }

private:
    const HeightMap* mMap;
    Wrap mWrap;
    // The max-height pyramid (core/max_pyramid.h, shared with `maxmip` and the cone-map builder
    // through its cache): level 0 has one cell per bilinear patch, W x H under repeat, (W+1) x (H+1)
    // under clamp where the outer cells stand for the unbounded constant strips.
    std::shared_ptr<const MaxPyramid> mPyramid;
};

}  // namespace plab
