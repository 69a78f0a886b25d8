// A preset: everything needed to reproduce one frame (docs/design.md "Presets"). Plain data with the
// documented defaults; reading and writing JSON lives in io/preset_io (nlohmann-json), so the
// core stays GLM + std. Paths here are already resolved (absolute or relative to the cwd).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/generators.h"
#include "core/heightmap.h"
#include "core/technique.h"

namespace plab {

inline constexpr int kPresetVersion = 1;

struct HeightMapSource {
    std::optional<std::string> file;  // resolved path; when absent, `generator` is used
    int channel = 0;                  // channel index in the file
    bool normalize = false;           // rescale float files to [0, 1] instead of refusing them
    bool invert = false;              // h = 1 - the value (a depth map: 1 = deep), after normalize
    GeneratorSpec generator;
};

// The albedo generators (AlbedoSource::generator), in the order the schema and the editor list
// them; the first is the default.
inline constexpr const char* kAlbedoGenerators[] = {"derived", "constant"};

struct AlbedoSource {
    // "derived": a colour ramp of the height map with a fine grid, so parallax shows unlit.
    // "constant": `color`. Or a file.
    std::string generator = kAlbedoGenerators[0];
    std::optional<std::string> file;
    glm::vec3 color{0.8f, 0.8f, 0.8f};
};

// A tangent-space normal map (docs/presets.md "normal_map"). The file stores n as 0.5 n + 0.5 per
// channel in the image's own frame: red to the right (+u), green toward the top of the image
// (`opengl`, "Y+") or toward its bottom (`directx`, "Y-"), blue out of the surface. plab's v grows
// down the image, so `opengl` green is -v and `directx` green is +v (core/normal_map.h).
enum class NormalConvention : uint8_t { OpenGl, DirectX };
const char* normalConventionName(NormalConvention convention);  // "opengl", "directx"
std::optional<NormalConvention> normalConventionFromName(std::string_view name);

struct NormalMapSource {
    std::string file;  // resolved path
    NormalConvention convention = NormalConvention::OpenGl;
};

struct Light {
    glm::vec3 direction{0.4f, 0.5f, 0.75f};  // world space, from the surface toward the light
    glm::vec3 color{1.0f, 1.0f, 1.0f};
    float intensity = 1.0f;
    float ambient = 0.2f;
};

enum class MeshKind { Plane, Sphere };
const char* meshName(MeshKind kind);
std::optional<MeshKind> meshFromName(std::string_view name);

struct Mesh;  // core/mesh.h

struct MeshSettings {
    MeshKind kind = MeshKind::Plane;  // ignored when `file` is set
    // A mesh file (glTF 2.0, OBJ, FBX): its resolved path, and its triangles as io read them
    // (io/mesh_io.h, loadScene), in world space with tangent frames, before uvScale and uvOffset.
    // Core reads no files: makeMesh uses `fileMesh`, which the preset's reader leaves empty.
    std::optional<std::string> file;
    std::shared_ptr<const Mesh> fileMesh;
    glm::vec2 uvScale{1.0f, 1.0f};   // repeats of the map across the mesh
    glm::vec2 uvOffset{0.0f, 0.0f};  // added to every uv (huge-uv tests)
    int segments = 64;               // sphere: longitude segments (latitude = half)
};

enum class Projection { Perspective, Orthographic };
// The JSON spellings, in enum order: what the reader, the writer, the schema and the editor's
// combo box list.
inline constexpr const char* kProjectionNames[] = {"perspective", "orthographic"};
const char* projectionName(Projection p);
std::optional<Projection> projectionFromName(std::string_view name);

struct Camera {
    // Orbit camera about `target`: azimuth about world +Z (0 deg looks along +Y), elevation
    // above the XY plane; the plane mesh lies in XY with its normal +Z.
    float azimuthDeg = 30.0f;
    float elevationDeg = 45.0f;
    float distance = 2.5f;
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    Projection projection = Projection::Perspective;
    float fovDeg = 45.0f;       // vertical, perspective
    float orthoHeight = 1.2f;   // world units visible vertically, orthographic
    // Set by the preset reader when the mesh is a file and the camera block gives none of
    // distance, target, ortho_height: loadScene then frames the mesh's bounds (frameBounds in
    // core/camera.h) and clears it. Never written: a saved preset holds the framed values.
    bool frameMesh = false;
};

struct CheckBlock {
    std::string reference;  // resolved path of the reference PNG
    std::string renderer;   // GL_RENDERER it was made on (replay says when it differs)
    // A pixel fails when any channel differs by more than failThreshold (0..1); the preset
    // fails when more than maxFailFraction of pixels fail or any differs by more than maxError.
    double failThreshold = 0.02;
    double maxFailFraction = 0.001;
    double maxError = 0.25;
};

struct Preset {
    std::string path;  // the file it came from (for messages and relative paths); may be empty
    std::string schema;  // "$schema" as written (an editor's schema URI); plab ignores it, saves keep it
    std::string description;
    TechniqueSettings technique;
    HeightMapSource heightMap;
    AlbedoSource albedo;
    std::optional<NormalMapSource> normalMap;  // absent: lighting uses the height gradient
    Wrap wrap = Wrap::Repeat;
    std::vector<std::string> effects{"lighting"};
    std::optional<Light> light = Light{};
    MeshSettings mesh;
    Camera camera;
    glm::ivec2 renderSize{384, 384};
    glm::vec3 background{0.1f, 0.1f, 0.12f};
    std::optional<CheckBlock> check;
};

}  // namespace plab
