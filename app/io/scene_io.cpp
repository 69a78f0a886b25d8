// Loading a preset's scene (io/scene_io.h).
#include "io/scene_io.h"

#include <fmt/format.h>

#include "core/camera.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/preset_io.h"

namespace plab {

LoadedScene loadScene(const std::string& presetPath) {
    LoadedScene scene;
    scene.preset = loadPreset(presetPath);
    // An unreadable image is named with the preset and the key that point at it.
    const auto named = [&](const char* pointer, auto load) {
        try {
            return load();
        } catch (const ImageError& e) {
            throw ImageError(fmt::format("{}: {}: {}", presetPath, pointer, e.what()));
        }
    };
    scene.heightMap = named(scene.preset.heightMap.file ? "/height_map/file" : "/height_map",
                            [&] { return loadHeightMap(scene.preset.heightMap); });
    scene.albedo = named(scene.preset.albedo.file ? "/albedo/file" : "/albedo",
                         [&] { return loadAlbedo(scene.preset.albedo, scene.heightMap); });
    if (scene.preset.mesh.file) {
        try {
            scene.preset.mesh.fileMesh = std::make_shared<const Mesh>(loadMeshFile(*scene.preset.mesh.file));
        } catch (const MeshFileError& e) {
            throw MeshFileError(fmt::format("{}: /mesh/file: {}", presetPath, e.what()));
        }
        if (scene.preset.camera.frameMesh) {
            const MeshBounds b = meshBounds(*scene.preset.mesh.fileMesh);
            frameBounds(scene.preset.camera, b.lo, b.hi);
        }
    }
    if (scene.preset.normalMap)
        scene.normalMap = named("/normal_map/file", [&] { return loadNormalMap(*scene.preset.normalMap); });
    return scene;
}

}  // namespace plab
