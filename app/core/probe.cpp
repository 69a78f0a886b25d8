// probeFragment and the error metrics of docs/design.md "Error of a technique".
#include "core/probe.h"

#include <cmath>

#include <glm/glm.hpp>

namespace plab {

double errorTexels(glm::dvec2 uv, glm::dvec2 exactUv, int width, int height) {
    return std::hypot((uv.x - exactUv.x) * width, (uv.y - exactUv.y) * height);
}

double signedErrorTexels(glm::dvec2 uv, glm::dvec2 exactUv, glm::dvec3 eyeTS, int width, int height) {
    const glm::dvec2 travel(-eyeTS.x * width, -eyeTS.y * height);  // the ray's uv direction, in texels
    const double len = glm::length(travel);
    if (!(len > 0.0) || !std::isfinite(len)) return 0.0;
    const glm::dvec2 delta((uv.x - exactUv.x) * width, (uv.y - exactUv.y) * height);
    return glm::dot(delta, travel / len);
}

ProbeResult probeFragment(const TechniqueSettings& settings, const ExactHitSolver& solver, glm::vec2 To,
                          glm::vec3 eyeTS, const std::vector<TechniqueKind>& kinds, glm::vec4 footprint) {
    ProbeResult out;
    out.To = To;
    const float len = glm::length(eyeTS);
    out.eyeTS = (std::isfinite(len) && len > 0.0f) ? eyeTS / len : eyeTS;
    const TechniqueSettings s = settings.sanitized();
    out.exact = solver.intersect(glm::dvec2(To), glm::dvec3(out.eyeTS), s.heightScale, s.referencePlane);
    const HeightMap& map = solver.map();
    for (TechniqueKind kind : kinds) {
        TechniqueSettings t = s;
        t.kind = kind;
        ProbedTechnique p;
        p.kind = kind;
        const TechniqueResources resources =
            needsResources(kind) ? techniqueResources(t, map, solver.wrap()) : TechniqueResources{};
        p.result = runTechnique(t, map, solver.wrap(), To, out.eyeTS, resources, footprint, true);
        if (out.exact.found()) {
            p.errorTexels = errorTexels(glm::dvec2(p.result.uv), out.exact.uv, map.width(), map.height());
            p.signedErrorTexels = signedErrorTexels(glm::dvec2(p.result.uv), out.exact.uv, glm::dvec3(out.eyeTS),
                                                    map.width(), map.height());
        }
        out.techniques.push_back(std::move(p));
    }
    return out;
}

}  // namespace plab
