// The Figure-7 cross-section of one fragment (the excerpt's ray, To, Tn and the true hit B), as
// plain (t, z) data built from probeFragment's output, so what the editor draws is what the CPU
// twins compute. Pure geometry (GLM + std); drawing it is the ui layer's business.
#pragma once

#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include "core/heightmap.h"
#include "core/probe.h"

namespace plab {

// The section's coordinates: t = signed distance along the ray's horizontal direction of travel
// (-E.xy, measured in texel space as signedErrorTexels does), in texels, 0 at To; z = height in
// the relief's units (uv units, 0 = the polygon, the relief is z = s * (h - r)). So for any answer
// on the ray, t(answer) - t(B) is its signed error: > 0 overshoot, < 0 undershoot.
struct SectionPoint {
    double t = 0.0;  // texels along the travel direction
    double z = 0.0;  // relief units
};

struct SectionAnswer {
    TechniqueKind kind = TechniqueKind::Flat;
    glm::dvec2 uv{0.0};
    SectionPoint onRay;         // (t of uv, the ray's z there): where the technique says the ray stops
    SectionPoint onRelief;      // (t of uv, s * (h(uv) - r)): the relief under its answer
    double offRayTexels = 0.0;  // distance of uv from the ray's line (offset limiting stays on it)
    std::vector<SectionPoint> samples;  // the ray position at each height fetch, in order
    std::optional<double> errorTexels, signedErrorTexels;  // from the probe
};

struct CrossSection {
    bool valid = false;          // E usable (E.z > 0); else only `To` is meaningful
    bool vertical = false;       // E.xy ~ 0: the ray has no horizontal direction, every t is 0
    glm::dvec2 travelOrigin{0.0};   // To (t = 0)
    glm::dvec2 travelUv{1.0, 0.0};  // uv step of one texel along t
    double heightScale = 0.0, referencePlane = 1.0;
    double zTop = 0.0, zBottom = 0.0;  // the slab: s * (1 - r) and -s * r
    SectionPoint rayEntry, rayExit;    // the eye ray at zTop and at zBottom
    double tPerZ = 0.0;                // the ray: t(z) = -tPerZ * z
    std::vector<SectionPoint> profile; // z = s * (h(To + t * travelUv) - r), t ascending
    std::optional<SectionPoint> exact; // B (null where the probe has none)
    std::vector<SectionAnswer> answers;  // one per probed technique, in the probe's order
};

// t of a uv (texels along the travel direction, 0 at To).
double sectionT(const CrossSection& section, glm::dvec2 uv, int mapWidth, int mapHeight);

// Builds the section of `probe` (made with `settings`, on `map` with `wrap`). The profile spans the
// slab's ray [rayEntry.t, rayExit.t] widened by `marginTexels` each side (and every answer and
// sample), sampled `profileSamples` (>= 2) times with HeightMap::sample (double precision).
CrossSection buildCrossSection(const ProbeResult& probe, const TechniqueSettings& settings, const HeightMap& map,
                               Wrap wrap, int profileSamples = 400, double marginTexels = 2.0);

}  // namespace plab
