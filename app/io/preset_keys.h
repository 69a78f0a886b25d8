// The preset format's key table (docs/presets.md): every block, its keys, their JSON type, range,
// allowed names and one-line doc. The preset reader (io/preset_io.cpp) takes its known keys, types
// and ranges from here, and docs/preset.schema.json is generated from it (presetSchemaText), so the
// reader and the schema cannot drift apart. Defaults are not written here: the schema reads them
// from the writer's output for a default Preset, i.e. from core/preset.h's structs.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"

namespace plab {

// What one key's value may be. The reader checks the same shape (with its own one-line messages).
enum class KeyKind {
    Version,       // the integer format version (kPresetVersion)
    String,        // any string
    Boolean,
    Number,        // a finite number in `range`
    Integer,       // a whole number in `range` (32.0 counts as 32)
    Choice,        // one of `choices`
    Vector,        // `length` numbers in `range`; with `scalarAllowed`, one number stands for all
    Integers,      // one integer, or `length` integers, each in `range` ([w, h] sizes)
    IndexOrName,   // an integer in `range` or one of `choices` (channel: 0-3 or "r", "g", "b", "a")
    File,          // a non-empty file name, relative to the preset's folder
    EffectList,    // effect names (core/effects.h), each once, at most one debug view
    Block,         // an object: one of `blocks` (several: exactly one of them must match)
};

struct PresetBlock;

struct PresetKey {
    std::string key;
    KeyKind kind = KeyKind::String;
    std::string doc;
    ParamRange range{"", 0.0, 0.0};
    std::vector<std::string> choices;           // Choice, IndexOrName
    std::string what;                            // Choice: the reader's word for it ("unknown wrap mode")
    int length = 0;                              // Vector, Integers
    bool scalarAllowed = false;                  // Vector
    bool nullable = false;                       // null is a value (light: none; check: none)
    bool nonZero = false;                        // Vector: not every component 0
    bool deprecated = false;                     // an older spelling, still read
    std::vector<const PresetBlock*> blocks;      // Block
};

// Two keys that may not both be given (an older spelling and the key it became; mesh kind and
// file): the reader fails with `message` at the JSON path of key `at`; the schema has a
// dependentSchemas entry.
struct ExclusivePair {
    std::string key, other;
    std::string at;       // which of the two the reader's message names
    std::string message;  // the reader's one line
};

struct PresetBlock {
    std::string name;  // "camera"; a variant: "height_map (generator bricks)"
    std::string doc;
    std::vector<PresetKey> keys;
    std::vector<std::string> required;
    // The reader's message for a missing required key, where it checks it from the table (the
    // version key and the height map's and albedo's file-or-generator choice have their own logic).
    std::map<std::string, std::string> requiredMessages;
    std::vector<ExclusivePair> exclusive;

    const PresetKey* find(std::string_view key) const;
    // The key named `key`; a key the table lacks is a bug in the reader (std::logic_error).
    const PresetKey& at(std::string_view key) const;
    std::vector<std::string> keyNames(bool withDeprecated) const;
};

// The blocks, built once from core/limits.h, core/technique_table.h, core/generators.h and
// core/effects.h. `heightMapGenerator(name)` is null for an unknown generator.
struct PresetKeyTable {
    const PresetBlock& top;
    const PresetBlock& technique;
    const PresetBlock& heightMapFile;
    const PresetBlock* heightMapGenerator(std::string_view generator) const;
    const PresetBlock& albedoFile;
    const PresetBlock& albedoGenerator;
    const PresetBlock& normalMap;
    const PresetBlock& light;
    const PresetBlock& mesh;
    const PresetBlock& camera;
    const PresetBlock& render;
    const PresetBlock& check;
};
const PresetKeyTable& presetKeys();

// docs/preset.schema.json: JSON Schema draft 2020-12 of the format, from the table above and the
// writer's defaults. `plab schema` writes it; tests/io compares the committed file with it.
std::string presetSchemaText();

// What the schema cannot express and the reader checks (docs/presets.md "Schema"), one line each.
const std::vector<std::string>& readerOnlyChecks();

}  // namespace plab
