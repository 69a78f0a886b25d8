// The exact hit B of DESIGN.md, in double precision: the first point, coming from the eye, where
// the ray p(z) = (To + z * E.xy / E.z, z) meets the relief z = s * (h(u, v) - r), h bilinear
// between texel centres. Walks the bilinear patches the ray crosses (2D DDA in patch-relative
// coordinates), solves each patch's quadratic along the ray exactly (Ramsey, Potter & Hansen, JGT
// 2004), and skips empty space with a max-height pyramid. Stops at a documented work budget.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/heightmap.h"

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
    int64_t workBudget = int64_t(1) << 26;
};

class ExactHitSolver {
public:
    // Builds the max-height pyramid of `map` (its finest level holds the max of each bilinear
    // patch's four corners). The map must outlive the solver.
    ExactHitSolver(const HeightMap& map, Wrap wrap);

    // B for the fragment at To (uv) with texture-space eye vector E (normalised inside; E.z > 0
    // required), height scale s >= 0 and reference plane r in [0, 1]. s == 0 gives B = To.
    ExactHit intersect(glm::dvec2 To, glm::dvec3 eyeTS, double heightScale, double referencePlane,
                       const ExactHitOptions& options = {}) const;

    const HeightMap& map() const { return *mMap; }
    Wrap wrap() const { return mWrap; }

private:
    const HeightMap* mMap;
    Wrap mWrap;
    // Implementation data (the pyramid): defined by exact_hit.cpp.
    struct Level {
        int width = 0, height = 0;
        std::vector<float> maxHeight;
    };
    std::vector<Level> mPyramid;
};

}  // namespace plab
