// Presets to and from JSON files (docs/design.md "Presets"): versioned, every key but the version
// optional with its documented default, unknown keys and bad values refused with the file and JSON
// path named, paths resolved relative to the preset, saves atomic (temporary file + rename).
#pragma once

#include "core/error.h"

#include <stdexcept>
#include <string>

#include "core/preset.h"

namespace plab {

// One line: "<file>: <json path>: <what is wrong>" (or "<file>: <what>" for whole-file problems).
struct PresetError : ErrorOf<ErrorKind::BadInput, true> {  // core/error.h
    using ErrorOf::ErrorOf;
};

// What a preset file may be, checked before it is parsed (a bigger or deeper one is refused, so
// reading one costs at most a few times kMaxPresetBytes of memory): a preset needs about 2 KB and
// four levels of nesting.
inline constexpr size_t kMaxPresetBytes = size_t(4) << 20;
inline constexpr size_t kMaxJsonDepth = 32;

// Reads and validates a preset file; relative paths inside are resolved against its directory and
// files it names must exist and be readable.
Preset loadPreset(const std::string& path);
// Same, from text; `path` names it in messages and anchors relative paths. With `checkFiles`
// false, files the preset names need not exist (tools that only inspect a preset; save's check).
Preset parsePreset(const std::string& jsonText, const std::string& path, bool checkFiles = true);
// Serialises every field (defaults included, stable key order) with paths relative to `path`'s
// directory. Does not validate; non-finite numbers come out as null.
std::string presetToJson(const Preset& preset, const std::string& path);
// Writes presetToJson through writeFileAtomically (io/atomic_file.h): a failed save leaves the old
// file untouched and throws WriteError. Refuses (PresetError) a preset that would not load again.
void savePreset(const Preset& preset, const std::string& path);

}  // namespace plab
