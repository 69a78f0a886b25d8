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
    int width = 256;  // texels; core/limits.h kMapSizeRange
    int height = 256;
    std::map<std::string, double> params;  // keys from the generator's table; missing = default
};

struct GeneratorParamInfo {
    const char* key;
    double defaultValue;
    double min;
    double max;
    const char* doc;
    bool integer = false;  // the value must be a whole number (counts, periods, seeds)
};

struct GeneratorInfo {
    const char* name;
    const char* doc;
    std::vector<GeneratorParamInfo> params;
};

// Every generator: bricks, bumps, sine, pyramids, pillars, steps, noise, spikes, pits, holes,
// thin_walls, hex_tiles, constant.
const std::vector<GeneratorInfo>& generators();
const GeneratorInfo* findGenerator(std::string_view name);
// "bricks, bumps, ..." for messages and help.
std::string generatorNameList();

// Throws std::invalid_argument with a one-line message naming the generator and parameter when the
// name, a key or a value (or the size) is invalid, e.g.
//   generator "bricks": parameter "mortar": 0.9 is outside [0, 0.4]
// Non-finite values and fractions given to whole-number parameters are refused the same way.
void validateGeneratorSpec(const GeneratorSpec& spec);

// The generator's underlying function h(u, v) in [0, 1] (validates `spec` like generateHeightMap).
// It is 1-periodic in u and v by construction of each generator (integer counts and lattice
// periods), not by reducing (u, v) modulo 1 first, so tests can check h(u + k, v + l) = h(u, v).
// `spikes` is defined on the texel grid of spec.width x spec.height (one texel per spike).
double generatorHeightAt(const GeneratorSpec& spec, double u, double v);

// Throws std::invalid_argument with a one-line message naming the generator and parameter when the
// name, a key or a value (or the size) is invalid. Output tiles seamlessly under `repeat` and lies
// in [0, 1]: texel (i, j) = generatorHeightAt(spec, (i + .5) / W, (j + .5) / H).
HeightMap generateHeightMap(const GeneratorSpec& spec);

// The default albedo (RGB, linear, in [0, 1], same size as the map): a colour ramp by height with
// a faint grid of lines every 1/8 tile, so that an unlit scene still shows the parallax shift.
// Low is dark warm brown, mid tan, high light cream. A grid line is the one texel column (row)
// whose span [i/W, (i+1)/W) holds a multiple of 1/8, darkened to 80%; maps under 16 texels on a
// side get no lines on that axis (they would cover it).
Image deriveAlbedo(const HeightMap& map);

// dh/du and dh/dv (2 channels, per uv unit, central differences between texels, wrapped per
// `wrap`): the shaders form the normal of z = s * (h - r) as normalize(-s*dh/du, -s*dh/dv, 1).
// Repeat: (h[i+1] - h[i-1]) * W / 2 with wrapped indices. Clamp: the same inside, one-sided
// (h[1] - h[0]) * W and (h[W-1] - h[W-2]) * W at the edges; a 1-texel axis gives 0.
Image heightGradient(const HeightMap& map, Wrap wrap);

}  // namespace plab
