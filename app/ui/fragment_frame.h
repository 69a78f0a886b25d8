// The surface under a viewport pixel, found on the CPU (the camera's ray against the mesh's
// triangles): its tangent frame (dP/du, dP/dv, n) and the light vector in texture space, which the
// renderer's float targets do not carry. GL-free; the eye vector itself comes from the GPU's targets.
#pragma once

#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/camera.h"
#include "core/mesh.h"

namespace plab::ui {

struct FragmentFrame {
    glm::vec3 position{0.0f};  // world
    glm::vec3 dPdu{0.0f}, dPdv{0.0f}, normal{0.0f, 0.0f, 1.0f};  // world, interpolated like the shader's
    glm::vec2 uv{0.0f};          // To, interpolated
    glm::vec3 eyeTS{0.0f};       // toward the eye, texture space (docs/design.md "Units and spaces")
    glm::vec3 lightTS{0.0f};     // toward the light, texture space; zero without a light
};

// Nearest triangle hit by the ray through the centre of `pixel` ((0, 0) = top left of a `size`
// image). Null when the ray misses the mesh.
std::optional<FragmentFrame> fragmentFrame(const Mesh& mesh, const CameraFrame& camera, glm::ivec2 size,
                                           glm::ivec2 pixel, const std::optional<glm::vec3>& lightDirection);

}  // namespace plab::ui
