// Orbit camera: eye on a sphere about the target, azimuth about +Z, elevation above XY.
#include "core/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/glm.hpp>

#include "core/limits.h"

namespace plab {

CameraFrame cameraFrame(const Camera& camera, float aspect) {
    const Camera d;
    const float az = glm::radians(float(kAzimuthRange.clamp(camera.azimuthDeg, d.azimuthDeg)));
    const float el = glm::radians(float(kElevationRange.clamp(camera.elevationDeg, d.elevationDeg)));
    const float distance = float(kDistanceRange.clamp(camera.distance, d.distance));
    // Unit vector from the target toward the eye; azimuth 0 puts the eye on -Y looking along +Y.
    const glm::vec3 toEye(std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el));
    // d(toEye)/d(elevation): perpendicular to toEye at every elevation, so lookAt never degenerates.
    const glm::vec3 up(-std::sin(el) * std::sin(az), std::sin(el) * std::cos(az), std::cos(el));

    CameraFrame f;
    f.eye = camera.target + toEye * distance;
    f.forward = -toEye;
    f.up = up;
    f.view = glm::lookAt(f.eye, camera.target, up);
    // distance + 4 for every shipped preset (distance <= 4); farther for framed mesh files.
    const float farPlane = distance + std::max(4.0f, distance);
    const float safeAspect = std::isfinite(aspect) && aspect > 0.0f ? aspect : 1.0f;
    if (camera.projection == Projection::Orthographic) {
        const float h = float(kOrthoHeightRange.clamp(camera.orthoHeight, d.orthoHeight)) * 0.5f;
        f.projection = glm::ortho(-h * safeAspect, h * safeAspect, -h, h, 0.01f * distance, farPlane);
    } else {
        const float fov = glm::radians(float(kFovRange.clamp(camera.fovDeg, d.fovDeg)));
        f.projection = glm::perspective(fov, safeAspect, std::max(0.02f * distance, 1e-3f), farPlane);
    }
    f.viewProjection = f.projection * f.view;
    return f;
}

void frameBounds(Camera& camera, glm::vec3 lo, glm::vec3 hi) {
    const Camera d;
    const double radius = std::max(0.5 * glm::length(glm::dvec3(hi) - glm::dvec3(lo)), 1e-3);
    const double fov = glm::radians(kFovRange.clamp(camera.fovDeg, d.fovDeg));
    const double distance = radius / (0.9 * std::sin(0.5 * fov));
    camera.target = glm::vec3(kTargetRange.clamp(0.5 * (double(lo.x) + double(hi.x)), 0.0),
                              kTargetRange.clamp(0.5 * (double(lo.y) + double(hi.y)), 0.0),
                              kTargetRange.clamp(0.5 * (double(lo.z) + double(hi.z)), 0.0));
    camera.distance = float(kDistanceRange.clamp(distance, d.distance));
    if (camera.projection == Projection::Orthographic)
        camera.orthoHeight = float(kOrthoHeightRange.clamp(2.0 * radius / 0.9, d.orthoHeight));
    camera.frameMesh = false;
}

WorldRay pixelRay(const CameraFrame& frame, glm::ivec2 size, glm::dvec2 pixel) {
    const glm::dmat4 inv = glm::inverse(glm::dmat4(frame.viewProjection));
    // Pixel centres; NDC y grows up while image rows grow down.
    const double nx = (pixel.x + 0.5) / size.x * 2.0 - 1.0;
    const double ny = 1.0 - (pixel.y + 0.5) / size.y * 2.0;
    glm::dvec4 nearP = inv * glm::dvec4(nx, ny, -1.0, 1.0);
    glm::dvec4 farP = inv * glm::dvec4(nx, ny, 1.0, 1.0);
    nearP /= nearP.w;
    farP /= farP.w;
    WorldRay ray;
    ray.origin = glm::dvec3(nearP);
    ray.direction = glm::normalize(glm::dvec3(farP) - glm::dvec3(nearP));
    return ray;
}

}  // namespace plab
