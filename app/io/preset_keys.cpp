// The preset key table (io/preset_keys.h) and the JSON Schema generated from it. Adding a key: add
// it to its block below (kind, doc, range from core/limits.h), read it in io/preset_io.cpp through
// the block (Reader::field), write it in toJsonTree, regenerate docs/preset.schema.json with
// `plab schema -o docs/preset.schema.json`; tests/io/preset_schema_test.cpp checks all three agree.
//
// [SECTION] Ranges only the preset format has
// [SECTION] The blocks
// [SECTION] Schema generation
#include "io/preset_keys.h"

#include <deque>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/effects.h"
#include "core/generators.h"
#include "core/heightmap.h"
#include "core/preset.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "io/preset_io.h"

namespace plab {

const PresetKey* PresetBlock::find(std::string_view key) const {
    for (const PresetKey& k : keys)
        if (k.key == key) return &k;
    return nullptr;
}

const PresetKey& PresetBlock::at(std::string_view key) const {
    if (const PresetKey* k = find(key)) return *k;
    throw std::logic_error("preset key table: block \"" + name + "\" has no key \"" + std::string(key) + "\"");
}

std::vector<std::string> PresetBlock::keyNames(bool withDeprecated) const {
    std::vector<std::string> out;
    for (const PresetKey& k : keys)
        if (withDeprecated || !k.deprecated) out.push_back(k.key);
    return out;
}

namespace {

using Json = nlohmann::ordered_json;

// ----------------------------------------------------------------------------------------------
// [SECTION] Ranges only the preset format has
// ----------------------------------------------------------------------------------------------

constexpr ParamRange kChannelRange{"channel", 0, 3};
constexpr ParamRange kDirectionRange{"direction", -1e6, 1e6};  // light direction components
constexpr ParamRange kOldVolumeRange{"distance_volume_size", 1, 256};

// Small builders, so each row below reads as one line of the format's reference.
PresetKey plain(std::string key, KeyKind kind, std::string doc) {
    PresetKey k;
    k.key = std::move(key);
    k.kind = kind;
    k.doc = std::move(doc);
    return k;
}
PresetBlock named(std::string name, std::string doc) {
    PresetBlock b;
    b.name = std::move(name);
    b.doc = std::move(doc);
    return b;
}
PresetKey number(std::string key, ParamRange range, std::string doc) {
    PresetKey k = plain(std::move(key), KeyKind::Number, std::move(doc));
    k.range = range;
    return k;
}
PresetKey integer(std::string key, ParamRange range, std::string doc) {
    PresetKey k = number(std::move(key), range, std::move(doc));
    k.kind = KeyKind::Integer;
    return k;
}
PresetKey vector(std::string key, int length, ParamRange range, std::string doc, bool scalarAllowed = false) {
    PresetKey k = number(std::move(key), range, std::move(doc));
    k.kind = KeyKind::Vector;
    k.length = length;
    k.scalarAllowed = scalarAllowed;
    return k;
}
PresetKey integers(std::string key, int length, ParamRange range, std::string doc) {
    PresetKey k = number(std::move(key), range, std::move(doc));
    k.kind = KeyKind::Integers;
    k.length = length;
    return k;
}
PresetKey choice(std::string key, std::vector<std::string> names, std::string doc, std::string what) {
    PresetKey k = plain(std::move(key), KeyKind::Choice, std::move(doc));
    k.choices = std::move(names);
    k.what = std::move(what);
    return k;
}
PresetKey block(std::string key, std::vector<const PresetBlock*> blocks, std::string doc, bool nullable = false) {
    PresetKey k = plain(std::move(key), KeyKind::Block, std::move(doc));
    k.blocks = std::move(blocks);
    k.nullable = nullable;
    return k;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] The blocks
// ----------------------------------------------------------------------------------------------

// One row per key, in the order the writer writes them. Other engineers' new keys (a mesh file, a
// normal map) go into their block here; a new block is a new PresetBlock and a Block key in `top`.
struct Table {
    std::deque<PresetBlock> blocks;  // stable addresses
    std::map<std::string, const PresetBlock*, std::less<>> generators;
    PresetBlock* add(PresetBlock b) { return &blocks.emplace_back(std::move(b)); }

    const PresetBlock* technique;
    const PresetBlock* heightMapFile;
    const PresetBlock* albedoFile;
    const PresetBlock* albedoGenerator;
    const PresetBlock* normalMap;
    const PresetBlock* light;
    const PresetBlock* mesh;
    const PresetBlock* camera;
    const PresetBlock* render;
    const PresetBlock* check;
    const PresetBlock* top;

    Table() {
        // technique: the name, then core/technique_table.h's settings, then the older spelling.
        {
            PresetBlock t = named("technique", "the technique and its parameters (core/technique_table.h)");
            std::vector<std::string> names;
            for (const TechniqueInfo& info : techniques()) names.emplace_back(info.name);
            t.keys.push_back(choice("name", names, "the technique", "technique"));
            for (const SettingInfo& s : techniqueSettings())
                t.keys.push_back(s.integer() ? integer(s.key, s.range, s.doc) : number(s.key, s.range, s.doc));
            PresetKey old = integers(kOldVolumeRange.key, 3, kOldVolumeRange,
                                     "older spelling of distance_layers: [u, v, height] voxels or one integer; "
                                     "the height is read as distance_layers");
            old.deprecated = true;
            t.keys.push_back(old);
            t.exclusive.push_back({kOldVolumeRange.key, kDistanceLayersRange.key, kOldVolumeRange.key,
                                   std::string("the older spelling of \"") + kDistanceLayersRange.key +
                                       "\" (its height count); give one of them"});
            technique = add(std::move(t));
        }
        {
            PresetBlock h = named("height_map (file)", "the height field h(u, v) from an image file");
            h.keys.push_back(plain("file", KeyKind::File, "image path, relative to the preset's folder"));
            PresetKey channel = plain("channel", KeyKind::IndexOrName, "channel holding the height");
            channel.range = kChannelRange;
            channel.choices = {"r", "g", "b", "a"};
            h.keys.push_back(channel);
            h.keys.push_back(plain("normalize", KeyKind::Boolean,
                                   "rescale a float file to [0, 1] instead of refusing values outside it"));
            h.keys.push_back(plain("invert", KeyKind::Boolean, "a depth map (1 = deep): h = 1 - the value"));
            h.required = {"file"};
            heightMapFile = add(std::move(h));
        }
        // One variant per generator (core/generators.h): its name, size, invert and its parameters.
        for (const GeneratorInfo& g : plab::generators()) {
            PresetBlock h = named(std::string("height_map (generator ") + g.name + ")", g.doc);
            h.keys.push_back(choice("generator", {g.name}, "the generator", "generator"));
            h.keys.push_back(integers(kMapSizeRange.key, 2, kMapSizeRange, "texels: [width, height] or one integer"));
            h.keys.push_back(plain("invert", KeyKind::Boolean, "h = 1 - the generated value"));
            for (const GeneratorParamInfo& p : g.params) {
                const ParamRange r{p.key, p.min, p.max};
                h.keys.push_back(p.integer ? integer(p.key, r, p.doc) : number(p.key, r, p.doc));
            }
            h.required = {"generator"};
            generators[g.name] = add(std::move(h));
        }
        {
            PresetBlock a = named("albedo (file)", "surface colour from an image file (sRGB)");
            a.keys.push_back(plain("file", KeyKind::File, "image path, relative to the preset's folder"));
            a.required = {"file"};
            albedoFile = add(std::move(a));
            PresetBlock b = named("albedo (generator)", "surface colour, generated");
            b.keys.push_back(choice("generator", {std::begin(kAlbedoGenerators), std::end(kAlbedoGenerators)},
                                    "derived: a colour ramp of the height; constant: color", "albedo generator"));
            b.keys.push_back(vector("color", 3, kUnitRange, "linear colour (constant; ignored by derived)"));
            b.required = {"generator"};
            albedoGenerator = add(std::move(b));
        }
        {
            PresetBlock n = named("normal_map", "a tangent-space normal map for lighting (core/normal_map.h)");
            n.keys.push_back(plain("file", KeyKind::File, "image path, relative to the preset's folder"));
            n.keys.push_back(choice("convention",
                                    {normalConventionName(NormalConvention::OpenGl),
                                     normalConventionName(NormalConvention::DirectX)},
                                    "green up the image (opengl) or down it (directx)", "normal map convention"));
            n.required = {"file"};
            n.requiredMessages["file"] = "needs \"file\" (the normal map image, relative to the preset)";
            normalMap = add(std::move(n));
        }
        {
            PresetBlock l = named("light", "the light, world space");
            PresetKey dir = vector(kDirectionRange.key, 3, kDirectionRange,
                                   "from the surface toward the light; normalised by the renderer");
            dir.nonZero = true;
            l.keys.push_back(dir);
            l.keys.push_back(vector("color", 3, kUnitRange, "linear colour"));
            l.keys.push_back(number(kIntensityRange.key, kIntensityRange, "multiplies color"));
            l.keys.push_back(number("ambient", kUnitRange, "ambient fraction"));
            light = add(std::move(l));
        }
        {
            PresetBlock m = named("mesh", "the surface");
            m.keys.push_back(choice("kind", {meshName(MeshKind::Plane), meshName(MeshKind::Sphere)},
                                    "plane: in XY, normal +Z; sphere", "mesh kind"));
            m.keys.push_back(plain("file", KeyKind::File,
                                   "a mesh file (glTF 2.0, OBJ, FBX), relative to the preset's folder; instead of kind"));
            m.keys.push_back(vector(kUvScaleRange.key, 2, kUvScaleRange, "repeats of the map across the mesh", true));
            m.keys.push_back(vector(kUvOffsetRange.key, 2, kUvOffsetRange, "added to every uv", true));
            m.keys.push_back(integer(kSegmentsRange.key, kSegmentsRange, "sphere: longitude segments"));
            m.exclusive.push_back({"kind", "file", "kind", "give either \"kind\" (plane, sphere) or \"file\", not both"});
            m.exclusive.push_back({"file", kSegmentsRange.key, kSegmentsRange.key,
                                   "applies to the sphere, not to a mesh file"});
            mesh = add(std::move(m));
        }
        {
            PresetBlock c = named("camera", "orbit camera about target");
            c.keys.push_back(number(kAzimuthRange.key, kAzimuthRange, "degrees about world +Z (0 looks along +Y)"));
            c.keys.push_back(number(kElevationRange.key, kElevationRange, "degrees above the XY plane"));
            c.keys.push_back(number(kDistanceRange.key, kDistanceRange, "eye to target, world units"));
            c.keys.push_back(vector(kTargetRange.key, 3, kTargetRange, "orbit centre, world units"));
            c.keys.push_back(choice("projection", {std::begin(kProjectionNames), std::end(kProjectionNames)}, "projection", "projection"));
            c.keys.push_back(number(kFovRange.key, kFovRange, "vertical field of view, perspective"));
            c.keys.push_back(number(kOrthoHeightRange.key, kOrthoHeightRange,
                                    "world units visible vertically, orthographic"));
            camera = add(std::move(c));
        }
        {
            PresetBlock r = named("render", "frame size and background");
            r.keys.push_back(integers(kRenderSizeRange.key, 2, kRenderSizeRange, "pixels: [width, height] or one integer"));
            r.keys.push_back(vector("background", 3, kUnitRange, "clear colour"));
            render = add(std::move(r));
        }
        {
            PresetBlock k = named("check", "what plab replay compares against");
            k.keys.push_back(plain("reference", KeyKind::File, "reference PNG, relative to the preset"));
            k.keys.push_back(plain("renderer", KeyKind::String, "GL_RENDERER the reference was made on"));
            k.keys.push_back(number("fail_threshold", kUnitRange, "a pixel fails when a channel differs by more"));
            k.keys.push_back(number("max_fail_fraction", kUnitRange, "most failing pixels, as a fraction"));
            k.keys.push_back(number("max_error", kUnitRange, "largest channel difference allowed anywhere"));
            k.required = {"reference"};
            k.requiredMessages["reference"] = "needs \"reference\" (the reference image, relative to the preset)";
            check = add(std::move(k));
        }
        {
            PresetBlock t = named("preset", "a Parallax Lab preset (docs/presets.md)");
            t.keys.push_back(plain("plab_preset", KeyKind::Version, "format version"));
            t.keys.push_back(plain("description", KeyKind::String, "free text"));
            t.keys.push_back(block("technique", {technique}, "technique and its parameters"));
            std::vector<const PresetBlock*> heightForms{heightMapFile};
            for (const GeneratorInfo& g : plab::generators()) heightForms.push_back(generators.at(g.name));
            t.keys.push_back(block("height_map", heightForms, "the height field: a file or a generator"));
            t.keys.push_back(block("albedo", {albedoFile, albedoGenerator}, "surface colour: a file or a generator"));
            t.keys.push_back(block("normal_map", {normalMap}, "tangent-space normal map; null: none", true));
            t.keys.push_back(choice("wrap", {wrapName(Wrap::Repeat), wrapName(Wrap::Clamp)}, "texture wrap of every map", "wrap mode"));
            t.keys.push_back(plain("effects", KeyKind::EffectList, "effects the scene calls for"));
            t.keys.push_back(block("light", {light}, "the light; null: none", true));
            t.keys.push_back(block("mesh", {mesh}, "the surface"));
            t.keys.push_back(block("camera", {camera}, "orbit camera"));
            t.keys.push_back(block("render", {render}, "frame size and background"));
            t.keys.push_back(block("check", {check}, "replay's reference and tolerances; null: none", true));
            // Last, so that messages list plab's own keys first.
            t.keys.push_back(plain("$schema", KeyKind::String, "the schema's URI, for editors; ignored by plab"));
            t.required = {"plab_preset"};
            top = add(std::move(t));
        }
    }
};

const Table& table() {
    static const Table t;
    return t;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Schema generation
// ----------------------------------------------------------------------------------------------

Json rangeSchema(const ParamRange& r, const char* type) {
    return Json{{"type", type}, {"minimum", r.min}, {"maximum", r.max}};
}

// `defaults`: the writer's value at this key for a default Preset (absent: no default).
Json keySchema(const PresetKey& k, const Json* defaults);

Json blockSchema(const PresetBlock& b, const Json* defaults) {
    Json s{{"type", "object"}, {"title", b.name}, {"description", b.doc}};
    Json props = Json::object();
    for (const PresetKey& k : b.keys) {
        const Json* d = defaults && defaults->is_object() && defaults->contains(k.key) ? &(*defaults)[k.key] : nullptr;
        props[k.key] = keySchema(k, d);
    }
    s["properties"] = props;
    s["additionalProperties"] = false;
    if (!b.required.empty()) s["required"] = b.required;
    if (!b.exclusive.empty()) {
        Json dep = Json::object();
        // A key excluding several others: "not" any of them.
        for (const ExclusivePair& e : b.exclusive) {
            const std::string& a = e.key;
            const Json req{{"required", {e.other}}};
            if (!dep.contains(a))
                dep[a] = Json{{"not", req}};
            else if (dep[a]["not"].contains("anyOf"))
                dep[a]["not"]["anyOf"].push_back(req);
            else
                dep[a]["not"] = Json{{"anyOf", {dep[a]["not"], req}}};
        }
        s["dependentSchemas"] = dep;
    }
    return s;
}

Json keySchema(const PresetKey& k, const Json* defaults) {
    Json s;
    switch (k.kind) {
        case KeyKind::Version: s = {{"const", kPresetVersion}}; break;
        case KeyKind::String: s = {{"type", "string"}}; break;
        case KeyKind::Boolean: s = {{"type", "boolean"}}; break;
        case KeyKind::Number: s = rangeSchema(k.range, "number"); break;
        case KeyKind::Integer: s = rangeSchema(k.range, "integer"); break;
        case KeyKind::Choice:
            s = k.choices.size() == 1 ? Json{{"const", k.choices[0]}} : Json{{"enum", k.choices}};
            break;
        case KeyKind::Vector: {
            Json array{{"type", "array"},
                       {"items", rangeSchema(k.range, "number")},
                       {"minItems", k.length},
                       {"maxItems", k.length}};
            if (k.nonZero) array["not"] = {{"items", {{"const", 0}}}};
            s = k.scalarAllowed ? Json{{"oneOf", {rangeSchema(k.range, "number"), array}}} : array;
            break;
        }
        case KeyKind::Integers:
            s = {{"oneOf",
                  {rangeSchema(k.range, "integer"),
                   {{"type", "array"}, {"items", rangeSchema(k.range, "integer")}, {"minItems", k.length},
                    {"maxItems", k.length}}}}};
            break;
        case KeyKind::IndexOrName: s = {{"oneOf", {rangeSchema(k.range, "integer"), {{"enum", k.choices}}}}}; break;
        case KeyKind::File: s = {{"type", "string"}, {"minLength", 1}}; break;
        case KeyKind::EffectList: {
            std::vector<std::string> all, debug;
            for (std::string_view n : effectNames()) all.emplace_back(n);
            for (const DebugViewInfo& d : kDebugViewTable)
                if (d.view != DebugView::None) debug.emplace_back(d.name);
            s = {{"type", "array"},
                 {"items", {{"enum", all}}},
                 {"uniqueItems", true},
                 {"contains", {{"enum", debug}}},
                 {"minContains", 0},
                 {"maxContains", 1}};
            break;
        }
        case KeyKind::Block: {
            if (k.blocks.size() == 1) {
                s = blockSchema(*k.blocks[0], defaults);
            } else {
                Json forms = Json::array();
                for (const PresetBlock* b : k.blocks) forms.push_back(blockSchema(*b, nullptr));
                s = {{"type", "object"}, {"oneOf", forms}};
            }
            if (k.nullable) s = {{"oneOf", {{{"type", "null"}}, s}}};
            break;
        }
    }
    // Title and doc first, for editors' hovers; the default from the writer where it has one.
    Json out{{"description", k.doc}};
    if (k.deprecated) out["deprecated"] = true;
    if (defaults && k.kind != KeyKind::Block) out["default"] = *defaults;
    if (defaults && k.kind == KeyKind::Block && defaults->is_null()) out["default"] = nullptr;
    for (auto& [key, value] : s.items()) out[key] = value;
    return out;
}

}  // namespace

const PresetBlock* PresetKeyTable::heightMapGenerator(std::string_view generator) const {
    const auto& g = table().generators;
    const auto it = g.find(generator);
    return it == g.end() ? nullptr : it->second;
}

const PresetKeyTable& presetKeys() {
    const Table& t = table();
    static const PresetKeyTable keys{*t.top,   *t.technique, *t.heightMapFile, *t.albedoFile, *t.albedoGenerator,
                                     *t.normalMap, *t.light, *t.mesh, *t.camera, *t.render, *t.check};
    return keys;
}

std::string presetSchemaText() {
    // Defaults: what the writer writes for a default Preset (core/preset.h's values).
    const Json defaults = Json::parse(presetToJson(Preset{}, "preset.json"));
    Json schema{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                {"$comment",
                 "Generated by `plab schema` from app/io/preset_keys.cpp, the preset reader's key table; "
                 "do not edit by hand. Checks the reader makes that a schema cannot: "}};
    std::string comment = schema["$comment"].get<std::string>();
    for (size_t i = 0; i < readerOnlyChecks().size(); ++i) comment += (i ? "; " : "") + readerOnlyChecks()[i];
    schema["$comment"] = comment + ".";
    const Json top = blockSchema(presetKeys().top, &defaults);  // named: items() does not keep it alive
    for (const auto& [key, value] : top.items()) schema[key] = value;
    return schema.dump(2) + "\n";
}

const std::vector<std::string>& readerOnlyChecks() {
    static const std::vector<std::string> checks = {
        "JSON syntax, repeated keys, nesting depth and file size (a schema sees parsed JSON)",
        "the version's own messages (newer, older)",
        "files named by height_map.file, albedo.file, normal_map.file and mesh.file exist and are readable "
        "(and a mesh file loads)",
        "debug_error is refused with its own reason (the schema's effect enum simply lacks it)",
        "a generator's rules beyond its parameter ranges (validateGeneratorSpec)",
    };
    return checks;
}

}  // namespace plab
