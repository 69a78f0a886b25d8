// Procedural height maps (deterministic everywhere: integer-hash noise, no std:: distributions),
// and the maps derived from a height map: the default albedo and the height gradient the shaders
// build lighting normals from. Each generator documents its parameters in one table that the
// preset reader validates against (unknown key or out-of-range value = error naming it).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/heightmap.h"
#include "core/image.h"

namespace plab {

struct GeneratorSpec {
    std::string name = "bumps";
    int width = 256;
    int height = 256;
    std::map<std::string, double> params;  // keys from the generator's table; missing = default
};

struct GeneratorParamInfo {
    const char* key;
    double defaultValue;
    double min;
    double max;
    const char* doc;
};

struct GeneratorInfo {
    const char* name;
    const char* doc;
    std::vector<GeneratorParamInfo> params;
};

// Every generator: bricks, bumps, sine, pyramids, pillars, steps, noise, spikes, constant.
const std::vector<GeneratorInfo>& generators();
const GeneratorInfo* findGenerator(std::string_view name);

// Throws std::invalid_argument with a one-line message naming the generator and parameter when the
// name, a key or a value (or the size) is invalid. Output tiles seamlessly under `repeat` and lies
// in [0, 1].
HeightMap generateHeightMap(const GeneratorSpec& spec);

// The default albedo (RGB, linear, in [0, 1], same size as the map): a colour ramp by height with
// a faint grid of lines every 1/8 tile, so that an unlit scene still shows the parallax shift.
Image deriveAlbedo(const HeightMap& map);

// dh/du and dh/dv (2 channels, per uv unit, central differences between texels, wrapped per
// `wrap`): the shaders form the normal of z = s * (h - r) as normalize(-s*dh/du, -s*dh/dv, 1).
Image heightGradient(const HeightMap& map, Wrap wrap);

}  // namespace plab
