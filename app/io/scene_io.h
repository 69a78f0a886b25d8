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

// loadPreset + its height map, albedo and normal map. PresetError / ImageError propagate; an unreadable image
// is named with the preset and the key that points at it ("p.json: /height_map/file: ...").
LoadedScene loadScene(const std::string& presetPath);

}  // namespace plab
