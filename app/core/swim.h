// Texture swim, measured (issue 23 item 3; the excerpt's first-named artefact). As the view's
// elevation theta changes with the azimuth held, the true surface point B seen at a fixed polygon
// point To moves over the texture at mB = d uv_B / d theta and the technique's shown point at
// mT = d uv_T / d theta (central differences of +-0.5 degree here). Split the shown motion against
// the true one, in a metric (texels, or screen pixels through the pixel's footprint):
//     k = clamp(mT . mB / |mB|^2, 0, 1),
//     flattening = (1 - k) |mB|   (true parallax motion that is missing),
//     swim = |mT - k mB|          (motion beyond, across or against the true motion).
// Flat texturing is all flattening and no swim; the exact hit is neither. Pure (GLM + std).
#pragma once

#include <optional>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/exact_hit.h"
#include "core/image.h"
#include "core/technique.h"
#include "core/work_control.h"

namespace plab {

// The motions, in uv per degree of elevation.
struct ViewMotion {
    glm::dvec2 technique{0.0};  // mT
    glm::dvec2 exact{0.0};      // mB
};

// mT and mB at (To, E): E's elevation moved by +-halfStepDeg with its azimuth held, the technique
// (its CPU twin, `resources` for its structures) and B at both. nullopt where B is undefined at
// either, or E cannot be tilted (not front-facing, or within halfStepDeg of the horizon or the zenith
// pole, where the azimuth is undefined). `footprint`: the pixel's, for the technique's footprint
// limits (core/technique.h runTechnique), held through the tilt; zero: none.
std::optional<ViewMotion> viewMotion(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                     const TechniqueResources& resources, const ExactHitSolver& solver, glm::vec2 To,
                                     glm::vec3 E, double halfStepDeg = 0.5, glm::vec4 footprint = glm::vec4(0.0f));

struct SwimSplit {
    double swim = 0.0, flattening = 0.0;  // per degree, in the metric the motions were given in
};
// The split above of motions already in one metric (k = 0 where |mB| is 0).
SwimSplit splitSwim(glm::dvec2 mT, glm::dvec2 mB);

// The motions in texels of a W x H map, and in screen pixels through a footprint J (uv per pixel,
// core/screen_error.h; nullopt where J is singular).
SwimSplit swimTexels(const ViewMotion& m, int width, int height);
std::optional<SwimSplit> swimPixels(const ViewMotion& m, const glm::dmat2& J);

// Swim in screen pixels per degree at every `stride`-th pixel of a frame's float targets (both
// axes, from (0, 0); core/image.h layout, NaN on the background): what the editor's swim heat map
// shows. At each grid pixel, viewMotion at its To and E (the technique's footprint input and the
// metric J from footprintAt), NaN where the pixel is background, the view cannot tilt, B is
// undefined or J is singular. `control`: cancel (WorkCancelled, checked at every sample) and the
// fraction of grid rows done.
struct SwimField {
    int width = 0, height = 0;  // of the targets
    int stride = 1;
    int gridWidth = 0, gridHeight = 0;
    std::vector<float> swimPx;  // gridWidth * gridHeight, row-major
    long long samples = 0;      // grid pixels with a value
    long long undefined = 0;    // surface grid pixels without one
    // The value for target pixel (x, y): its grid cell's.
    float at(int x, int y) const { return swimPx[size_t(y / stride) * size_t(gridWidth) + size_t(x / stride)]; }
};
SwimField swimField(const Image& uvTo, const Image& eyeSteps, const TechniqueSettings& settings, const HeightMap& map,
                    Wrap wrap, const TechniqueResources& resources, const ExactHitSolver& solver, int stride,
                    const WorkControl& control = {});

}  // namespace plab
