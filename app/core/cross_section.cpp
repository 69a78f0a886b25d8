// buildCrossSection: probe output -> (t, z) points of the Figure-7 section (core/cross_section.h).
#include "core/cross_section.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace plab {

namespace {
glm::dvec2 texelsOf(glm::dvec2 uv, int w, int h) { return {uv.x * w, uv.y * h}; }
}  // namespace

double sectionT(const CrossSection& section, glm::dvec2 uv, int mapWidth, int mapHeight) {
    if (section.vertical) return 0.0;
    const glm::dvec2 d = texelsOf(uv - section.travelOrigin, mapWidth, mapHeight);
    const glm::dvec2 dir = texelsOf(section.travelUv, mapWidth, mapHeight);  // unit in texel space
    return glm::dot(d, dir);
}

CrossSection buildCrossSection(const ProbeResult& probe, const TechniqueSettings& settings, const HeightMap& map,
                               Wrap wrap, int profileSamples, double marginTexels) {
    CrossSection out;
    const TechniqueSettings s = settings.sanitized();
    const int w = map.width(), h = map.height();
    const glm::dvec3 E(probe.eyeTS);
    out.travelOrigin = glm::dvec2(probe.To);
    out.heightScale = s.heightScale;
    out.referencePlane = s.referencePlane;
    out.zTop = double(s.heightScale) * (1.0 - double(s.referencePlane));
    out.zBottom = -s.heightScale * s.referencePlane;
    if (!(E.z > 0.0) || !std::isfinite(E.x) || !std::isfinite(E.y) || map.empty()) return out;
    out.valid = true;

    const glm::dvec2 travelTexels(-E.x * w, -E.y * h);  // as signedErrorTexels measures it
    const double len = glm::length(travelTexels);
    out.vertical = !(len > 1e-9 * std::max(w, h));
    if (!out.vertical) {
        const glm::dvec2 unit = travelTexels / len;
        out.travelUv = {unit.x / w, unit.y / h};
        out.tPerZ = len / E.z;
    } else {
        out.travelUv = {1.0 / w, 0.0};
    }
    out.rayEntry = {-out.tPerZ * out.zTop, out.zTop};
    out.rayExit = {-out.tPerZ * out.zBottom, out.zBottom};
    const auto relief = [&](glm::dvec2 uv) { return out.heightScale * (map.sample(uv.x, uv.y, wrap) - out.referencePlane); };
    const auto rayZ = [&](double t, double fallback) { return out.vertical ? fallback : -t / out.tPerZ; };

    double tMin = std::min(out.rayEntry.t, out.rayExit.t), tMax = std::max(out.rayEntry.t, out.rayExit.t);
    const auto widen = [&](double t) {
        tMin = std::min(tMin, t);
        tMax = std::max(tMax, t);
    };
    if (probe.exact.found()) {
        out.exact = SectionPoint{sectionT(out, probe.exact.uv, w, h), probe.exact.z};
        widen(out.exact->t);
    }
    for (const ProbedTechnique& p : probe.techniques) {
        SectionAnswer a;
        a.kind = p.kind;
        a.uv = glm::dvec2(p.result.uv);
        const double t = sectionT(out, a.uv, w, h);
        const double zRelief = relief(a.uv);
        a.onRay = {t, rayZ(t, zRelief)};
        a.onRelief = {t, zRelief};
        const glm::dvec2 d = texelsOf(a.uv - out.travelOrigin, w, h);
        a.offRayTexels = out.vertical ? glm::length(d) : std::sqrt(std::max(0.0, glm::dot(d, d) - t * t));
        for (const glm::vec3& sample : p.result.samples) {
            const double ts = sectionT(out, glm::dvec2(sample.x, sample.y), w, h);
            a.samples.push_back({ts, double(sample.z)});
            widen(ts);
        }
        a.errorTexels = p.errorTexels;
        a.signedErrorTexels = p.signedErrorTexels;
        widen(t);
        out.answers.push_back(std::move(a));
    }
    tMin -= marginTexels;
    tMax += marginTexels;
    const int n = std::max(profileSamples, 2);
    out.profile.reserve(size_t(n));
    for (int i = 0; i < n; ++i) {
        const double t = tMin + (tMax - tMin) * double(i) / double(n - 1);
        out.profile.push_back({t, relief(out.travelOrigin + t * out.travelUv)});
    }
    return out;
}

}  // namespace plab
