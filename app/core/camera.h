// The orbit camera of a preset as matrices, and the inverse: the world-space ray through a pixel.
// Pure math (GLM); GL conventions (clip z in [-1, 1], pixel (0, 0) at the image's top left here).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/preset.h"

namespace plab {

struct CameraFrame {
    glm::vec3 eye{0.0f};      // world position (orthographic: a point far back along the view axis)
    glm::vec3 forward{0.0f};  // unit, from the eye toward the target
    glm::vec3 up{0.0f};       // unit, never parallel to forward (elevation +-90 is fine)
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::mat4 viewProjection{1.0f};
};

// The far plane lies max(4, distance) beyond the target (a scene up to that radius is not clipped).
CameraFrame cameraFrame(const Camera& camera, float aspect);

// Points the camera at the box's centre from a distance at which its bounding sphere (radius r)
// fills 90% of the vertical field of view: r / (0.9 sin(fov / 2)); orthographic: ortho_height
// 2r / 0.9, the same distance. Azimuth, elevation and projection are kept; values are clamped to
// core/limits.h. Clears `frameMesh`.
void frameBounds(Camera& camera, glm::vec3 lo, glm::vec3 hi);

struct WorldRay {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0};  // unit
};
// Ray through the centre of pixel (x, y) of a width x height image, (0, 0) = top left.
WorldRay pixelRay(const CameraFrame& frame, glm::ivec2 size, glm::dvec2 pixel);

}  // namespace plab
