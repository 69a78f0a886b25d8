// Tangent-space normal maps decoded into plab's texture space (docs/design.md "Units and spaces":
// u right, v down the image, z out of the surface). Pure: the io layer reads the file (linear,
// whatever its bit depth), this turns its RGB into unit normals the lighting effect samples.
#pragma once

#include <glm/vec3.hpp>

#include "core/image.h"
#include "core/preset.h"

namespace plab {

// One texel: n = 2 rgb - 1 in the image's frame (x right, y up for `opengl`, down for `directx`,
// z out), then in texture space (x, -y, z) for opengl and (x, y, z) for directx (v grows down the
// image), renormalised. A zero, non-finite or otherwise unnormalisable texel gives (0, 0, 1), the
// unperturbed surface, so no NaN reaches the shader.
glm::vec3 decodeNormal(glm::vec3 encoded, NormalConvention convention);
// Every texel of `encoded` (at least 3 channels; the rest, e.g. a height in alpha, ignored) as
// a 3-channel image of unit texture-space normals.
Image decodeNormalMap(const Image& encoded, NormalConvention convention);
// The inverse for one unit texture-space normal: what a file in `convention` stores (in [0, 1]).
// For tests and generated maps.
glm::vec3 encodeNormal(glm::vec3 normal, NormalConvention convention);

}  // namespace plab
