// Texture swim (core/swim.h).
#include "core/swim.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "core/screen_error.h"

namespace plab {

std::optional<ViewMotion> viewMotion(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                     const TechniqueResources& resources, const ExactHitSolver& solver, glm::vec2 To,
                                     glm::vec3 E, double halfStepDeg, glm::vec4 footprint) {
    const glm::dvec3 e = glm::normalize(glm::dvec3(E));
    if (!std::isfinite(e.x) || !std::isfinite(e.y) || !std::isfinite(e.z)) return std::nullopt;
    const double theta = std::asin(std::clamp(e.z, -1.0, 1.0)), phi = std::atan2(e.y, e.x);
    const double d = halfStepDeg * M_PI / 180.0;
    const double lo = theta - d, hi = theta + d;
    // Both tilts front-facing and short of the pole (at 90 degrees the azimuth is undefined).
    if (!(lo > 1e-6) || !(hi < M_PI / 2.0 - 1e-9) || !(std::hypot(e.x, e.y) > 1e-9)) return std::nullopt;
    auto tilted = [&](double t) { return glm::dvec3(std::cos(t) * std::cos(phi), std::cos(t) * std::sin(phi), std::sin(t)); };
    const glm::dvec3 eLo = tilted(lo), eHi = tilted(hi);
    const double s = settings.heightScale, r = settings.referencePlane;
    const ExactHit bLo = solver.intersect(glm::dvec2(To), eLo, s, r), bHi = solver.intersect(glm::dvec2(To), eHi, s, r);
    if (!bLo.found() || !bHi.found()) return std::nullopt;
    const TechniqueResult tLo = runTechnique(settings, map, wrap, To, glm::vec3(eLo), resources, footprint);
    const TechniqueResult tHi = runTechnique(settings, map, wrap, To, glm::vec3(eHi), resources, footprint);
    const double perDeg = 1.0 / (2.0 * halfStepDeg);
    ViewMotion m;
    m.technique = (glm::dvec2(tHi.uv) - glm::dvec2(tLo.uv)) * perDeg;
    m.exact = (bHi.uv - bLo.uv) * perDeg;
    return m;
}

SwimSplit splitSwim(glm::dvec2 mT, glm::dvec2 mB) {
    const double b2 = glm::dot(mB, mB);
    const double k = b2 > 0.0 ? std::clamp(glm::dot(mT, mB) / b2, 0.0, 1.0) : 0.0;
    SwimSplit out;
    out.flattening = (1.0 - k) * std::sqrt(b2);
    out.swim = glm::length(mT - k * mB);
    return out;
}

SwimSplit swimTexels(const ViewMotion& m, int width, int height) {
    const glm::dvec2 scale(width, height);
    return splitSwim(m.technique * scale, m.exact * scale);
}

SwimField swimField(const Image& uvTo, const Image& eyeSteps, const TechniqueSettings& settings, const HeightMap& map,
                    Wrap wrap, const TechniqueResources& resources, const ExactHitSolver& solver, int stride,
                    const WorkControl& control) {
    SwimField f;
    f.width = uvTo.width;
    f.height = uvTo.height;
    f.stride = std::max(stride, 1);
    f.gridWidth = (f.width + f.stride - 1) / f.stride;
    f.gridHeight = (f.height + f.stride - 1) / f.stride;
    f.swimPx.assign(size_t(f.gridWidth) * size_t(f.gridHeight), NAN);
    for (int gy = 0; gy < f.gridHeight; ++gy) {
        control.report(double(gy) / double(std::max(f.gridHeight, 1)));
        for (int gx = 0; gx < f.gridWidth; ++gx) {
            control.throwIfCancelled();
            const int x = gx * f.stride, y = gy * f.stride;
            if (std::isnan(uvTo.at(x, y, 0))) continue;  // background
            const glm::vec2 To(uvTo.at(x, y, 2), uvTo.at(x, y, 3));
            const glm::vec3 E(eyeSteps.at(x, y, 0), eyeSteps.at(x, y, 1), eyeSteps.at(x, y, 2));
            const std::optional<glm::dmat2> J = footprintAt(uvTo, x, y);
            std::optional<SwimSplit> sp;
            if (J)
                if (const std::optional<ViewMotion> m =
                        viewMotion(settings, map, wrap, resources, solver, To, E, 0.5, footprintOf(*J)))
                    sp = swimPixels(*m, *J);
            if (!sp) {
                ++f.undefined;
                continue;
            }
            f.swimPx[size_t(gy) * size_t(f.gridWidth) + size_t(gx)] = float(sp->swim);
            ++f.samples;
        }
    }
    control.report(1.0);
    return f;
}

std::optional<SwimSplit> swimPixels(const ViewMotion& m, const glm::dmat2& J) {
    // J maps pixels to uv; through J^-1 a motion in uv is one in pixels (undefined where singular).
    if (!errorPixels(J, glm::dvec2(1.0, 0.0)) || !errorPixels(J, glm::dvec2(0.0, 1.0))) return std::nullopt;
    const glm::dmat2 inv = glm::inverse(J);
    return splitSwim(inv * m.technique, inv * m.exact);
}

}  // namespace plab
