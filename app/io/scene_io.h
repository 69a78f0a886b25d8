// A preset and the maps it names, loaded together: what every command and the editor open.
#pragma once

#include <string>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"

namespace plab {

struct LoadedScene {
    Preset preset;
    HeightMap heightMap;
    Image albedo;
    Image normalMap;  // decoded (core/normal_map.h); empty when the preset names none
};

// loadPreset + its height map, albedo, normal map and mesh file (preset.mesh.fileMesh; the camera
// framed on its bounds when preset.camera.frameMesh). PresetError / ImageError / MeshFileError
// propagate; an unreadable file is named with the preset and the key that points at it
// ("p.json: /height_map/file: ...").
LoadedScene loadScene(const std::string& presetPath);

}  // namespace plab
