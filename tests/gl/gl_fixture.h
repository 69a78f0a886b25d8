// Shared by the GL tier: one headless context for the whole test binary (OSMesa's llvmpipe; EGL
// where PLAB_GL=egl, as the gl.TwinOnEgl entry runs the twin suite), a renderer over the source
// tree's shaders, and small preset builders.
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/preset.h"
#include "gl/renderer.h"
#include <cstdlib>

#include "platform/headless_context.h"

namespace plab::test {

inline HeadlessContext& glContext() {
    static const std::unique_ptr<HeadlessContext> context = [] {  // lives until exit; one per process
        const char* gl = std::getenv("PLAB_GL");
        return makeHeadlessContext(gl && std::string(gl) == "egl" ? GlBackend::Egl : GlBackend::Osmesa);
    }();
    return *context;
}

inline Renderer& glRenderer() {
    glContext();
    static Renderer renderer(std::string(PLAB_SOURCE_DIR) + "/shaders");
    return renderer;
}

inline Preset makePreset(TechniqueKind technique, const std::string& generator, MeshKind mesh, float elevationDeg,
                         float heightScale = 0.06f, float referencePlane = 1.0f, glm::ivec2 size = {96, 96}) {
    Preset p;
    p.technique.kind = technique;
    p.technique.heightScale = heightScale;
    p.technique.referencePlane = referencePlane;
    p.technique.minSteps = 8;
    p.technique.maxSteps = 24;
    p.technique.refineSteps = 5;
    p.heightMap.generator.name = generator;
    p.heightMap.generator.width = 64;
    p.heightMap.generator.height = 64;
    p.mesh.kind = mesh;
    p.camera.elevationDeg = elevationDeg;
    p.camera.azimuthDeg = 25.0f;
    p.camera.distance = mesh == MeshKind::Sphere ? 3.2f : 2.2f;
    p.renderSize = size;
    return p;
}

// Texel distance between two uv in a W x H map (docs/design.md "Error of a technique").
inline double texelDistance(double du, double dv, int width, int height) {
    return std::hypot(du * width, dv * height);
}

}  // namespace plab::test
