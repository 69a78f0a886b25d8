// `plab export ... --data DIR`: the data an exported shader reads, as files an engine loads, and a
// JSON manifest (DIR/manifest.json) naming each file with its binding, format, size, filtering and
// wrap (docs/design.md "Export data"). 2D textures are 32-bit float OpenEXR (one channel named Y,
// two or three R, G, B, a two-channel texture's B zero), scanline 0 (the top of the file) at v = 0,
// the first row to upload; the max pyramid's
// buffer texture and the distance volume are raw little-endian float32 in a documented order. A
// whole-shader export also gets the preset's mesh (raw vertices and indices: what the shader's
// varyings come from) and camera, so a client can draw the preset from the files alone.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/scene_io.h"

namespace plab {

struct ExportDataRequest {
    std::string source;         // the preset's path, as the manifest names it
    std::string format;         // the export's --format (for the manifest)
    bool structures2D = false;  // the PLAB_STRUCTURES_2D variant (glsl-es): the pyramid as a 2D texture
    bool function = false;      // --function: the technique's textures alone, no albedo, mesh or camera
};

// Checks that DIR can take the files: it is new, empty, or holds an earlier manifest of plab's (a
// folder of anything else is refused, so nothing a user put there is overwritten). Throws
// ImageError (bad input, exit 2: one line naming DIR) otherwise. Call before anything is written.
void checkExportDataDir(const std::string& dir, const std::string& presetPath);

// Writes every file the variant of `scene` reads into `dir` (each atomically, io/atomic_file.h),
// then the manifest; returns the manifest. WriteError (exit 3, one line) when DIR cannot be made
// or a file cannot be written.
nlohmann::ordered_json writeExportData(const LoadedScene& scene, const ExportDataRequest& request, const std::string& dir);

}  // namespace plab
