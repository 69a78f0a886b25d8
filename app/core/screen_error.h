// A technique's error as the artist sees it: in screen pixels (docs/design.md "Error in screen
// pixels"). The uv error Δuv = uv - uv(B) is mapped through the pixel's own footprint,
//     error_px = |J⁻¹ Δuv|,   J = ∂To/∂(x, y),
// J the screen-space derivatives of the polygon's interpolated uv (what dFdx/dFdy give; columns
// ∂To/∂x, ∂To/∂y in uv per pixel, x to the right, y down the image): the distance on screen, in
// pixels, between where the shown texel is drawn and where it would be drawn without the error.
// Where J is about singular (a silhouette pixel, seen edge-on) the figure is undefined: the
// callers count those pixels apart. Pure (GLM + std).
#pragma once

#include <optional>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

#include "core/image.h"

namespace plab {

// |det J| below this fraction of |J|² (Frobenius) counts as singular: the pixel's footprint is a
// sliver (the surface seen within about 1e-4 rad of edge-on).
inline constexpr double kSingularFootprint = 1e-4;

// J at pixel (x, y) of a uvTo target (core/image.h layout, 4 channels, To in channels 2 and 3,
// NaN on background): central differences of To where both neighbours along an axis are covered,
// one-sided where one is, nullopt where neither is (an isolated pixel) or (x, y) is background.
std::optional<glm::dmat2> footprintAt(const Image& uvTo, int x, int y);

// |J⁻¹ Δuv| in pixels; nullopt when J is singular (kSingularFootprint) or not finite.
std::optional<double> errorPixels(const glm::dmat2& J, glm::dvec2 deltaUv);

}  // namespace plab
