// One fragment, looked at closely: the exact hit B and, for each technique asked for, its answer,
// steps, samples and error against B (docs/design.md "Error of a technique"). What `plab probe`
// prints, what the bench aggregates and what the editor's cross-section draws.
#pragma once

#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/exact_hit.h"
#include "core/technique.h"

namespace plab {

// hypot(du * W, dv * H) on unwrapped uv.
double errorTexels(glm::dvec2 uv, glm::dvec2 exactUv, int width, int height);
// (uv - B) projected on the ray's direction of travel (-E.xy, in texel space): > 0 overshoot (beyond
// B, an occluder missed), < 0 undershoot. 0 when the ray has no horizontal direction.
double signedErrorTexels(glm::dvec2 uv, glm::dvec2 exactUv, glm::dvec3 eyeTS, int width, int height);

struct ProbedTechnique {
    TechniqueKind kind = TechniqueKind::Flat;
    TechniqueResult result;                   // uv, steps, samples (recorded)
    std::optional<double> errorTexels;        // null when B is undefined
    std::optional<double> signedErrorTexels;  // null when B is undefined
};

struct ProbeResult {
    glm::vec2 To{0.0f};
    glm::vec3 eyeTS{0.0f};  // normalised (zero when unusable)
    ExactHit exact;
    std::vector<ProbedTechnique> techniques;
};

// Runs each technique in `kinds` with `settings` (its kind replaced) at (To, E). E is normalised
// here; a zero or non-finite E is passed on as is (every technique then returns To). `footprint`:
// the pixel's, for the footprint limits (core/technique.h runTechnique); zero: none.
ProbeResult probeFragment(const TechniqueSettings& settings, const ExactHitSolver& solver, glm::vec2 To,
                          glm::vec3 eyeTS, const std::vector<TechniqueKind>& kinds,
                          glm::vec4 footprint = glm::vec4(0.0f));

}  // namespace plab
