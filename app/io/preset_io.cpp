// Presets to and from JSON (docs/design.md "Presets", format reference in docs/presets.md): strict
// reading with one-line errors naming the file and JSON pointer, writing every field in a stable
// order, atomic saves. Files a preset names are only checked for readability; io/image_io decodes.
//
// [SECTION] Messages and JSON pointers
// [SECTION] Syntax: text to JSON, duplicate keys, line:column
// [SECTION] Reader: typed, range-checked values
// [SECTION] Reader: the preset's blocks
// [SECTION] Writer: Preset to JSON text
// [SECTION] Public API: load, parse, toJson, save
#include "io/preset_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "core/effects.h"
#include "core/limits.h"
#include "core/technique_table.h"
#include "io/atomic_file.h"

namespace plab {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Ranges the preset format needs that core/limits.h does not hold (nothing else reads them).
constexpr ParamRange kChannelRange{"channel", 0, 3};
constexpr ParamRange kDirectionRange{"direction", -1e6, 1e6};  // light direction components

constexpr std::array<std::string_view, 2> kAlbedoGenerators = {"derived", "constant"};
constexpr std::array<std::string_view, 4> kChannelNames = {"r", "g", "b", "a"};

// ----------------------------------------------------------------------------------------------
// [SECTION] Messages and JSON pointers
// ----------------------------------------------------------------------------------------------

// RFC 6901: "~" and "/" inside a key are escaped.
std::string pointerToken(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}
std::string child(const std::string& ptr, std::string_view key) {
    return ptr + "/" + pointerToken(key);
}
std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
}

// A JSON value as it would appear in the file, cut short for messages.
std::string shown(const Json& v) {
    std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}

template <class Names>
std::string joined(const Names& names) {
    std::string s;
    for (const auto& n : names) {
        if (!s.empty()) s += ", ";
        s += n;
    }
    return s;
}

// Messages are one line whatever a key or value holds.
std::string oneLine(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::replace(s.begin(), s.end(), '\r', ' ');
    return s;
}

size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
            diag = up;
        }
    }
    return row[b.size()];
}

// "did you mean" for a misspelt or shortened key (fov -> fov_deg).
std::string suggestion(std::string_view key, const std::vector<std::string>& known) {
    for (const auto& k : known) {
        const bool prefix = key.size() >= 3 && k.rfind(key, 0) == 0;
        if (prefix || editDistance(key, k) <= 2) return fmt::format("; did you mean \"{}\"?", k);
    }
    return "";
}

std::string errnoText(int err) {
    return std::generic_category().message(err);
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Syntax: text to JSON, duplicate keys, line:column
// ----------------------------------------------------------------------------------------------

// 1-based line and column (in characters, UTF-8 aware) of byte offset `offset`.
std::string lineColumn(std::string_view text, size_t offset) {
    offset = std::min(offset, text.size());
    size_t line = 1, column = 1;
    for (size_t i = 0; i < offset; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++line;
            column = 1;
        } else if ((c & 0xC0u) != 0x80u) {
            ++column;
        }
    }
    return fmt::format("line {}, column {}", line, column);
}

struct DuplicateKey {
    std::string pointer;
};
struct TooDeep {
    std::string pointer;
};

// nlohmann keeps the last of repeated keys silently; a preset with two "height_scale"s would be
// misread, so the parse callback tracks each open object's keys and the pointer to the value.
// It also refuses nesting deeper than kMaxJsonDepth before the tree grows (a preset needs four
// levels; a hundred thousand nested arrays overflowed the stack).
class DuplicateKeyCheck {
public:
    bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed) {
        using E = nlohmann::json::parse_event_t;
        switch (event) {
            case E::object_start:
            case E::array_start:
                if (mFrames.size() >= kMaxJsonDepth) throw TooDeep{pointer()};
                mFrames.push_back({event == E::array_start, 0, {}, {}});
                break;
            case E::key: {
                Frame& f = mFrames.back();
                f.key = parsed.get<std::string>();
                if (!f.keys.insert(f.key).second) throw DuplicateKey{pointer()};
                break;
            }
            case E::object_end:
            case E::array_end:
                mFrames.pop_back();
                elementDone();
                break;
            case E::value:
                elementDone();
                break;
        }
        return true;
    }

private:
    struct Frame {
        bool array;
        size_t index;  // arrays: elements completed so far
        std::string key;
        std::set<std::string> keys;
    };
    void elementDone() {
        if (!mFrames.empty() && mFrames.back().array) ++mFrames.back().index;
    }
    std::string pointer() const {
        std::string p;
        for (const Frame& f : mFrames) p = f.array ? child(p, f.index) : child(p, f.key);
        return p;
    }
    std::vector<Frame> mFrames;
};

Json parseJsonText(const std::string& text, const std::string& file) {
    try {
        return Json::parse(text, DuplicateKeyCheck{});
    } catch (const DuplicateKey& d) {
        throw PresetError(
            oneLine(fmt::format("{}: {}: duplicate key (each key may appear once)", file, d.pointer)));
    } catch (const TooDeep& d) {
        throw PresetError(oneLine(fmt::format("{}: {}: nested more than {} levels deep", file,
                                              d.pointer.empty() ? "/" : d.pointer, kMaxJsonDepth)));
    } catch (const nlohmann::json::parse_error& e) {
        // what(): "[json.exception.parse_error.101] parse error at line 3, column 7: <detail>";
        // `byte` is the 1-based offset of the last character read.
        std::string detail = e.what();
        const size_t at = detail.find(": ", detail.find("parse error"));
        if (at != std::string::npos) detail = detail.substr(at + 2);
        constexpr std::string_view kSyntax = "syntax error ";
        if (detail.rfind(kSyntax, 0) == 0)
            detail = detail.substr(kSyntax.size());
        else
            detail = ": " + detail;
        const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        throw PresetError(
            oneLine(fmt::format("{}: {}: JSON syntax error {}", file, lineColumn(text, offset), detail)));
    } catch (const nlohmann::json::out_of_range& e) {
        // 406: a number beyond double range (1e400). The lexer gives no position; the message
        // quotes the token, so find it in the text.
        std::string detail = e.what();
        const size_t q0 = detail.find('\'');
        const size_t q1 = q0 == std::string::npos ? q0 : detail.find('\'', q0 + 1);
        std::string where;
        if (q1 != std::string::npos) {
            const std::string token = detail.substr(q0 + 1, q1 - q0 - 1);
            const size_t pos = text.find(token);
            if (pos != std::string::npos) where = lineColumn(text, pos) + ": ";
            detail = fmt::format("number {} is too large to represent", token);
        }
        throw PresetError(oneLine(fmt::format("{}: {}{}", file, where, detail)));
    } catch (const nlohmann::json::exception& e) {
        throw PresetError(oneLine(fmt::format("{}: {}", file, e.what())));
    }
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Reader: typed, range-checked values
// ----------------------------------------------------------------------------------------------

class Reader {
public:
    Reader(std::string file, bool checkFiles)
        : mFile(std::move(file)), mBaseDir(fs::path(mFile).parent_path()), mCheckFiles(checkFiles) {}

    Preset read(const Json& root);

private:
    [[noreturn]] void fail(const std::string& ptr, const std::string& what) const {
        throw PresetError(oneLine(ptr.empty() ? fmt::format("{}: {}", mFile, what)
                                              : fmt::format("{}: {}: {}", mFile, ptr, what)));
    }

    const Json& object(const Json& v, const std::string& ptr) const {
        if (!v.is_object()) fail(ptr, "expected an object, got " + shown(v));
        return v;
    }
    // Every key of `obj` must be in `known`.
    // `alsoRead`: older spellings still read, left out of the message's list.
    void onlyKeys(const Json& obj, const std::string& ptr, const std::vector<std::string>& known,
                  const std::vector<std::string>& alsoRead = {}) const {
        for (const auto& item : obj.items())
            if (std::find(known.begin(), known.end(), item.key()) == known.end() &&
                std::find(alsoRead.begin(), alsoRead.end(), item.key()) == alsoRead.end())
                fail(child(ptr, item.key()),
                     fmt::format("unknown key (known: {}){}", joined(known), suggestion(item.key(), known)));
    }
    static const Json* find(const Json& obj, std::string_view key) {
        const auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    double number(const Json& v, const std::string& ptr) const {
        if (!v.is_number()) fail(ptr, "expected a number, got " + shown(v));
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(ptr, "expected a finite number, got " + shown(v));
        return d;
    }
    double ranged(const Json& v, const std::string& ptr, const ParamRange& range) const {
        const double d = number(v, ptr);
        if (!range.contains(d))
            fail(ptr, fmt::format("{} is outside [{}, {}]", shown(v), range.min, range.max));
        return d;
    }
    float rangedFloat(const Json& v, const std::string& ptr, const ParamRange& range) const {
        return static_cast<float>(ranged(v, ptr, range));
    }
    // 32 and 32.0 are the same JSON number; 3.5 and "32" are not integers.
    double whole(const Json& v, const std::string& ptr, const ParamRange& range) const {
        if (!v.is_number()) fail(ptr, "expected an integer, got " + shown(v));
        const double d = v.get<double>();
        if (!std::isfinite(d) || std::floor(d) != d) fail(ptr, "expected an integer, got " + shown(v));
        if (!range.contains(d))
            fail(ptr, fmt::format("{} is outside [{}, {}]", shown(v), range.min, range.max));
        return d;
    }
    // For ranges within int (steps, sizes, segments).
    int integer(const Json& v, const std::string& ptr, const ParamRange& range) const {
        return static_cast<int>(whole(v, ptr, range));
    }
    std::string string(const Json& v, const std::string& ptr) const {
        if (!v.is_string()) fail(ptr, "expected a string, got " + shown(v));
        return v.get<std::string>();
    }
    bool boolean(const Json& v, const std::string& ptr) const {
        if (!v.is_boolean()) fail(ptr, "expected true or false, got " + shown(v));
        return v.get<bool>();
    }
    // One of `names`; the message lists them.
    template <class Names>
    std::string choice(const Json& v, const std::string& ptr, const Names& names,
                       std::string_view what) const {
        const std::string s = string(v, ptr);
        if (std::find(names.begin(), names.end(), s) == names.end())
            fail(ptr, fmt::format("unknown {} {} (known: {})", what, shown(v), joined(names)));
        return s;
    }
    // [x, y, ...] of N numbers in `range`; with `scalarAllowed`, one number stands for all.
    template <int N>
    glm::vec<N, float> vec(const Json& v, const std::string& ptr, const ParamRange& range,
                           bool scalarAllowed = false) const {
        glm::vec<N, float> out(0.0f);
        if (scalarAllowed && v.is_number()) {
            out = glm::vec<N, float>(rangedFloat(v, ptr, range));
            return out;
        }
        if (!v.is_array())
            fail(ptr, fmt::format("expected an array of {} numbers{}, got {}", N,
                                  scalarAllowed ? " or a number" : "", shown(v)));
        if (v.size() != size_t(N)) fail(ptr, fmt::format("expected {} numbers, got {}", N, v.size()));
        for (int i = 0; i < N; ++i) out[i] = rangedFloat(v[size_t(i)], child(ptr, size_t(i)), range);
        return out;
    }
    // [w, h] or one integer for both.
    glm::ivec2 size(const Json& v, const std::string& ptr, const ParamRange& range) const {
        if (v.is_number()) {
            const int n = integer(v, ptr, range);
            return {n, n};
        }
        if (!v.is_array()) fail(ptr, "expected [width, height] or one integer, got " + shown(v));
        if (v.size() != 2) fail(ptr, fmt::format("expected 2 integers [width, height], got {}", v.size()));
        return {integer(v[0], child(ptr, size_t(0)), range), integer(v[1], child(ptr, size_t(1)), range)};
    }

    // Relative names are relative to the preset's directory; the result is lexically normal.
    std::string resolve(const std::string& name) const {
        const fs::path p(name);
        return (p.is_absolute() ? p : mBaseDir / p).lexically_normal().string();
    }
    std::string fileName(const Json& v, const std::string& ptr) const {
        const std::string name = string(v, ptr);
        if (name.empty()) fail(ptr, "expected a file name, got \"\"");
        return resolve(name);
    }
    // Files a preset needs at load time must exist and be readable now, not at first render.
    std::string readableFile(const Json& v, const std::string& ptr) const {
        const std::string path = fileName(v, ptr);
        if (!mCheckFiles) return path;
        std::error_code ec;
        if (fs::is_directory(path, ec))
            fail(ptr, fmt::format("cannot read \"{}\": {}", path, errnoText(EISDIR)));
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) fail(ptr, fmt::format("cannot read \"{}\": {}", path, errnoText(errno)));
        std::fclose(f);
        return path;
    }

    void readVersion(const Json& root) const;
    void readTechnique(const Json& v, const std::string& ptr, TechniqueSettings& t) const;
    void readHeightMap(const Json& v, const std::string& ptr, HeightMapSource& h) const;
    void readAlbedo(const Json& v, const std::string& ptr, AlbedoSource& a) const;
    void readNormalMap(const Json& v, const std::string& ptr, std::optional<NormalMapSource>& n) const;
    void readEffects(const Json& v, const std::string& ptr, std::vector<std::string>& effects) const;
    void readLight(const Json& v, const std::string& ptr, std::optional<Light>& light) const;
    void readMesh(const Json& v, const std::string& ptr, MeshSettings& m) const;
    void readCamera(const Json& v, const std::string& ptr, Camera& c) const;
    void readRender(const Json& v, const std::string& ptr, Preset& p) const;
    void readCheck(const Json& v, const std::string& ptr, std::optional<CheckBlock>& check) const;

    std::string mFile;
    fs::path mBaseDir;
    bool mCheckFiles;
};

// ----------------------------------------------------------------------------------------------
// [SECTION] Reader: the preset's blocks
// ----------------------------------------------------------------------------------------------

// The version decides how the rest is read, so it is checked before any other key.
void Reader::readVersion(const Json& root) const {
    const Json* v = find(root, "plab_preset");
    if (!v)
        fail("",
             fmt::format("not a plab preset: the version key \"plab_preset\" is missing (this build reads "
                         "{{\"plab_preset\": {}, ...}})",
                         kPresetVersion));
    if (!v->is_number() || !std::isfinite(v->get<double>()) ||
        std::floor(v->get<double>()) != v->get<double>())
        fail("/plab_preset", "expected an integer format version, got " + shown(*v));
    const double version = v->get<double>();
    if (version > kPresetVersion)
        fail("", fmt::format("plab_preset {} is newer than this build understands ({}): update plab",
                             shown(*v), kPresetVersion));
    if (version < 1)
        fail("", fmt::format("plab_preset {} is not a format version: versions start at 1 and no older "
                             "format exists",
                             shown(*v)));
}

Preset Reader::read(const Json& root) {
    if (!root.is_object())
        fail("", "expected a JSON object {\"plab_preset\": 1, ...} at the top, got " + shown(root));
    readVersion(root);
    onlyKeys(root, "",
             {"plab_preset", "description", "technique", "height_map", "albedo", "normal_map", "wrap", "effects",
              "light", "mesh", "camera", "render", "check"});
    Preset p;
    p.path = mFile;
    if (const Json* v = find(root, "description")) p.description = string(*v, "/description");
    if (const Json* v = find(root, "technique")) readTechnique(*v, "/technique", p.technique);
    if (const Json* v = find(root, "height_map")) readHeightMap(*v, "/height_map", p.heightMap);
    if (const Json* v = find(root, "albedo")) readAlbedo(*v, "/albedo", p.albedo);
    if (const Json* v = find(root, "normal_map")) readNormalMap(*v, "/normal_map", p.normalMap);
    if (const Json* v = find(root, "wrap")) {
        const std::array<std::string_view, 2> names = {wrapName(Wrap::Repeat), wrapName(Wrap::Clamp)};
        p.wrap = *wrapFromName(choice(*v, "/wrap", names, "wrap mode"));
    }
    if (const Json* v = find(root, "effects")) readEffects(*v, "/effects", p.effects);
    if (const Json* v = find(root, "light")) readLight(*v, "/light", p.light);
    if (const Json* v = find(root, "mesh")) readMesh(*v, "/mesh", p.mesh);
    if (const Json* v = find(root, "camera")) readCamera(*v, "/camera", p.camera);
    // A mesh file is framed by its bounds unless the camera block places the camera itself.
    if (p.mesh.file) {
        const Json* c = find(root, "camera");
        p.camera.frameMesh = !c || !c->is_object() ||
                             !(c->contains(kDistanceRange.key) || c->contains(kTargetRange.key) ||
                               c->contains(kOrthoHeightRange.key));
    }
    if (const Json* v = find(root, "render")) readRender(*v, "/render", p);
    if (const Json* v = find(root, "check")) readCheck(*v, "/check", p.check);
    // With no "height_map" the default generator is used: its parameters are stored too.
    if (!p.heightMap.file && p.heightMap.generator.params.empty())
        if (const GeneratorInfo* info = findGenerator(p.heightMap.generator.name))
            for (const GeneratorParamInfo& param : info->params)
                p.heightMap.generator.params[param.key] = param.defaultValue;
    return p;
}

// The keys and ranges are the technique table's (core/technique_table.h), in its order.
// `distance_volume_size` ([u, v, height] voxels, or one integer for all three) is the older
// spelling of `distance_layers`: its height is read as the layers, its u and v are checked in the
// old range [1, 256] and not used (the volume now has the map's own u, v resolution).
constexpr std::string_view kOldDistanceVolumeSize = "distance_volume_size";

void Reader::readTechnique(const Json& v, const std::string& ptr, TechniqueSettings& t) const {
    const Json& o = object(v, ptr);
    std::vector<std::string> known{"name"};
    for (const SettingInfo& s : techniqueSettings()) known.emplace_back(s.key);
    onlyKeys(o, ptr, known, {std::string(kOldDistanceVolumeSize)});
    if (const Json* f = find(o, "name")) {
        const std::string name = string(*f, child(ptr, "name"));
        const auto kind = techniqueFromName(name);
        if (!kind)
            fail(child(ptr, "name"),
                 fmt::format("unknown technique {} (known: {})", shown(*f), techniqueNameList()));
        t.kind = *kind;
    }
    // Each optional number in its documented range, named by its key.
    for (const SettingInfo& s : techniqueSettings()) {
        const Json* f = find(o, s.key);
        if (!f) continue;
        const std::string vptr = child(ptr, s.key);
        switch (s.type) {
            case SettingType::Float: s.set(t, rangedFloat(*f, vptr, s.range)); break;
            case SettingType::Int: s.set(t, integer(*f, vptr, s.range)); break;
        }
    }
    if (const Json* f = find(o, kOldDistanceVolumeSize)) {
        const std::string vptr = child(ptr, kOldDistanceVolumeSize);
        if (find(o, kDistanceLayersRange.key))
            fail(vptr, fmt::format("the older spelling of \"{}\" (its height count); give one of them",
                                   kDistanceLayersRange.key));
        constexpr ParamRange kOldRange{"distance_volume_size", 1, 256};
        const Json* layers = f;
        if (!f->is_number()) {
            if (!f->is_array() || f->size() != 3)
                fail(vptr, "expected [u, v, height] voxels or one integer, got " + shown(*f));
            for (size_t a = 0; a < 2; ++a) integer((*f)[a], child(vptr, a), kOldRange);
            layers = &(*f)[2];
        }
        const std::string lptr = f->is_number() ? vptr : child(vptr, size_t(2));
        t.distanceLayers = integer(*layers, lptr, kDistanceLayersRange);
    }
}

void Reader::readHeightMap(const Json& v, const std::string& ptr, HeightMapSource& h) const {
    const Json& o = object(v, ptr);
    const Json* file = find(o, "file");
    const Json* gen = find(o, "generator");
    if (file && gen) fail(ptr, "give either \"file\" or \"generator\", not both");
    if (!file && !gen) fail(ptr, "needs \"file\" (an image) or \"generator\" (a procedural map)");
    if (file) {
        onlyKeys(o, ptr, {"file", "channel", "normalize", "invert"});
        h.file = readableFile(*file, child(ptr, "file"));
        if (const Json* c = find(o, "channel")) {
            const std::string cptr = child(ptr, "channel");
            if (c->is_string())
                h.channel = int(std::find(kChannelNames.begin(), kChannelNames.end(),
                                          choice(*c, cptr, kChannelNames, "channel")) -
                                kChannelNames.begin());
            else if (c->is_number())
                h.channel = integer(*c, cptr, kChannelRange);
            else
                fail(cptr,
                     "expected a channel index 0-3 or one of \"r\", \"g\", \"b\", \"a\", got " + shown(*c));
        }
        if (const Json* n = find(o, "normalize")) h.normalize = boolean(*n, child(ptr, "normalize"));
        if (const Json* n = find(o, "invert")) h.invert = boolean(*n, child(ptr, "invert"));
        return;
    }
    const std::string gptr = child(ptr, "generator");
    const std::string name = string(*gen, gptr);
    const GeneratorInfo* info = findGenerator(name);
    if (!info) fail(gptr, fmt::format("unknown generator {} (known: {})", shown(*gen), generatorNameList()));
    std::vector<std::string> known = {"generator", kMapSizeRange.key, "invert"};
    for (const GeneratorParamInfo& param : info->params) known.emplace_back(param.key);
    onlyKeys(o, ptr, known);
    if (const Json* n = find(o, "invert")) h.invert = boolean(*n, child(ptr, "invert"));
    h.generator.name = name;
    if (const Json* s = find(o, kMapSizeRange.key)) {
        const glm::ivec2 size = this->size(*s, child(ptr, kMapSizeRange.key), kMapSizeRange);
        h.generator.width = size.x;
        h.generator.height = size.y;
    }
    // Every parameter is stored, defaults included, so the preset says what the map is made with.
    h.generator.params.clear();
    for (const GeneratorParamInfo& param : info->params) {
        double value = param.defaultValue;
        if (const Json* f = find(o, param.key)) {
            const ParamRange range{param.key, param.min, param.max};
            value = param.integer ? whole(*f, child(ptr, param.key), range)
                                  : ranged(*f, child(ptr, param.key), range);
        }
        h.generator.params[param.key] = value;
    }
    // The generator's own check, for any rule its table cannot express.
    try {
        validateGeneratorSpec(h.generator);
    } catch (const std::invalid_argument& e) {
        fail(ptr, e.what());
    }
}

void Reader::readAlbedo(const Json& v, const std::string& ptr, AlbedoSource& a) const {
    const Json& o = object(v, ptr);
    const Json* file = find(o, "file");
    const Json* gen = find(o, "generator");
    if (file && gen) fail(ptr, "give either \"file\" or \"generator\", not both");
    if (!file && !gen)
        fail(ptr, fmt::format("needs \"file\" or \"generator\" ({})", joined(kAlbedoGenerators)));
    if (file) {
        onlyKeys(o, ptr, {"file"});
        a.file = readableFile(*file, child(ptr, "file"));
        return;
    }
    // "color" is accepted with "derived" too (ignored there) so that a preset saved after switching
    // generators keeps the colour and still loads.
    onlyKeys(o, ptr, {"generator", "color"});
    a.generator = choice(*gen, child(ptr, "generator"), kAlbedoGenerators, "albedo generator");
    if (const Json* c = find(o, "color")) a.color = vec<3>(*c, child(ptr, "color"), kUnitRange);
}

// {"file": ..., "convention": "opengl" | "directx"}, or null (none, as when absent).
void Reader::readNormalMap(const Json& v, const std::string& ptr, std::optional<NormalMapSource>& n) const {
    if (v.is_null()) {
        n.reset();
        return;
    }
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr, {"file", "convention"});
    const Json* file = find(o, "file");
    if (!file) fail(ptr, "needs \"file\" (the normal map image, relative to the preset)");
    NormalMapSource source;
    source.file = readableFile(*file, child(ptr, "file"));
    if (const Json* c = find(o, "convention")) {
        const std::array<std::string_view, 2> names = {normalConventionName(NormalConvention::OpenGl),
                                                       normalConventionName(NormalConvention::DirectX)};
        source.convention = *normalConventionFromName(choice(*c, child(ptr, "convention"), names, "normal map convention"));
    }
    n = source;
}

void Reader::readEffects(const Json& v, const std::string& ptr, std::vector<std::string>& effects) const {
    if (!v.is_array()) fail(ptr, "expected an array of effect names, got " + shown(v));
    effects.clear();
    // Names, repeats, debug_error and a second debug view: the core's rules (core/effects.h), with
    // the JSON path of the entry at fault.
    for (size_t i = 0; i < v.size(); ++i) {
        const std::string name = string(v[i], child(ptr, i));
        if (const std::string problem = effectNameProblem(name, effects); !problem.empty()) fail(child(ptr, i), problem);
        effects.push_back(name);
    }
}

void Reader::readLight(const Json& v, const std::string& ptr, std::optional<Light>& light) const {
    if (v.is_null()) {
        light.reset();
        return;
    }
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr, {kDirectionRange.key, "color", kIntensityRange.key, "ambient"});
    Light l;
    if (const Json* f = find(o, kDirectionRange.key)) {
        l.direction = vec<3>(*f, child(ptr, kDirectionRange.key), kDirectionRange);
        if (l.direction == glm::vec3(0.0f))
            fail(child(ptr, kDirectionRange.key), "must not be zero (it is normalised)");
    }
    if (const Json* f = find(o, "color")) l.color = vec<3>(*f, child(ptr, "color"), kUnitRange);
    if (const Json* f = find(o, kIntensityRange.key))
        l.intensity = rangedFloat(*f, child(ptr, kIntensityRange.key), kIntensityRange);
    if (const Json* f = find(o, "ambient")) l.ambient = rangedFloat(*f, child(ptr, "ambient"), kUnitRange);
    light = l;
}

// `kind` (a built-in mesh) or `file` (a mesh file, loaded by loadScene: io/mesh_io.h), not both.
void Reader::readMesh(const Json& v, const std::string& ptr, MeshSettings& m) const {
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr, {"kind", "file", kUvScaleRange.key, kUvOffsetRange.key, kSegmentsRange.key});
    if (const Json* f = find(o, "file")) {
        if (find(o, "kind")) fail(child(ptr, "kind"), "give either \"kind\" (plane, sphere) or \"file\", not both");
        if (find(o, kSegmentsRange.key))
            fail(child(ptr, kSegmentsRange.key), "applies to the sphere, not to a mesh file");
        m.file = readableFile(*f, child(ptr, "file"));
    }
    if (const Json* f = find(o, "kind")) {
        const std::array<std::string_view, 2> names = {meshName(MeshKind::Plane), meshName(MeshKind::Sphere)};
        m.kind = *meshFromName(choice(*f, child(ptr, "kind"), names, "mesh kind"));
    }
    if (const Json* f = find(o, kUvScaleRange.key))
        m.uvScale = vec<2>(*f, child(ptr, kUvScaleRange.key), kUvScaleRange, true);
    if (const Json* f = find(o, kUvOffsetRange.key))
        m.uvOffset = vec<2>(*f, child(ptr, kUvOffsetRange.key), kUvOffsetRange, true);
    if (const Json* f = find(o, kSegmentsRange.key))
        m.segments = integer(*f, child(ptr, kSegmentsRange.key), kSegmentsRange);
}

constexpr std::array<std::string_view, 2> kProjectionNames = {"perspective", "orthographic"};

void Reader::readCamera(const Json& v, const std::string& ptr, Camera& c) const {
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr,
             {kAzimuthRange.key, kElevationRange.key, kDistanceRange.key, kTargetRange.key, "projection",
              kFovRange.key, kOrthoHeightRange.key});
    if (const Json* f = find(o, kAzimuthRange.key))
        c.azimuthDeg = rangedFloat(*f, child(ptr, kAzimuthRange.key), kAzimuthRange);
    if (const Json* f = find(o, kElevationRange.key))
        c.elevationDeg = rangedFloat(*f, child(ptr, kElevationRange.key), kElevationRange);
    if (const Json* f = find(o, kDistanceRange.key))
        c.distance = rangedFloat(*f, child(ptr, kDistanceRange.key), kDistanceRange);
    if (const Json* f = find(o, kTargetRange.key))
        c.target = vec<3>(*f, child(ptr, kTargetRange.key), kTargetRange);
    if (const Json* f = find(o, "projection"))
        c.projection =
            choice(*f, child(ptr, "projection"), kProjectionNames, "projection") == kProjectionNames[0]
                ? Projection::Perspective
                : Projection::Orthographic;
    if (const Json* f = find(o, kFovRange.key))
        c.fovDeg = rangedFloat(*f, child(ptr, kFovRange.key), kFovRange);
    if (const Json* f = find(o, kOrthoHeightRange.key))
        c.orthoHeight = rangedFloat(*f, child(ptr, kOrthoHeightRange.key), kOrthoHeightRange);
}

void Reader::readRender(const Json& v, const std::string& ptr, Preset& p) const {
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr, {kRenderSizeRange.key, "background"});
    if (const Json* f = find(o, kRenderSizeRange.key))
        p.renderSize = size(*f, child(ptr, kRenderSizeRange.key), kRenderSizeRange);
    if (const Json* f = find(o, "background"))
        p.background = vec<3>(*f, child(ptr, "background"), kUnitRange);
}

void Reader::readCheck(const Json& v, const std::string& ptr, std::optional<CheckBlock>& check) const {
    if (v.is_null()) {
        check.reset();
        return;
    }
    const Json& o = object(v, ptr);
    onlyKeys(o, ptr, {"reference", "renderer", "fail_threshold", "max_fail_fraction", "max_error"});
    CheckBlock c;
    const Json* ref = find(o, "reference");
    if (!ref) fail(ptr, "needs \"reference\" (the reference image, relative to the preset)");
    c.reference = fileName(*ref, child(ptr, "reference"));  // may not exist yet: replay --update makes it
    if (const Json* f = find(o, "renderer")) c.renderer = string(*f, child(ptr, "renderer"));
    if (const Json* f = find(o, "fail_threshold"))
        c.failThreshold = ranged(*f, child(ptr, "fail_threshold"), kUnitRange);
    if (const Json* f = find(o, "max_fail_fraction"))
        c.maxFailFraction = ranged(*f, child(ptr, "max_fail_fraction"), kUnitRange);
    if (const Json* f = find(o, "max_error")) c.maxError = ranged(*f, child(ptr, "max_error"), kUnitRange);
    check = c;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Writer: Preset to JSON text
// ----------------------------------------------------------------------------------------------

// The shortest decimal that reads back as the same float (0.08f is written 0.08, not
// 0.07999999821186066). Non-finite values become null, which the reader refuses.
Json num(float f) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    double d = 0.0;
    std::from_chars(buf, r.ptr, d);
    return std::isfinite(d) ? Json(d) : Json(nullptr);
}
Json num(double d) {
    return std::isfinite(d) ? Json(d) : Json(nullptr);
}
template <int N>
Json vecJson(const glm::vec<N, float>& v) {
    Json a = Json::array();
    for (int i = 0; i < N; ++i) a.push_back(num(v[i]));
    return a;
}

// `file` (absolute or relative to the cwd) as the preset at `presetPath` names it: relative to the
// preset's directory ("../maps/x.png" included), absolute when the two share nothing but the root
// (/usr/share/... from /home/...), where a chain of ".." would break as soon as either moves.
std::string relativeName(const std::string& file, const std::string& presetPath) {
    std::error_code ec;
    const fs::path f = fs::absolute(file, ec).lexically_normal();
    if (ec) return file;
    fs::path dir = fs::absolute(fs::path(presetPath).parent_path(), ec).lexically_normal();
    if (ec) return file;
    if (!dir.has_filename() && dir.has_relative_path()) dir = dir.parent_path();  // "/a/b/" -> "/a/b"
    const auto [fEnd, dEnd] = std::mismatch(f.begin(), f.end(), dir.begin(), dir.end());
    const bool onlyRootShared = std::distance(f.begin(), fEnd) <= 1;
    const fs::path rel = f.lexically_relative(dir);
    if (rel.empty() || onlyRootShared) return f.string();
    return rel.string();
}

Json toJsonTree(const Preset& p, const std::string& path) {
    Json j;
    j["plab_preset"] = kPresetVersion;
    j["description"] = p.description;

    Json& t = j["technique"];
    t["name"] = techniqueName(p.technique.kind);
    // In the table's order. A key that is not alwaysWritten (the structure techniques' own) is
    // written for the technique that reads it, or when it differs from the default (so that nothing
    // a user set is lost, and older presets keep their text).
    const TechniqueInfo* technique = findTechnique(p.technique.kind);
    for (const SettingInfo& s : techniqueSettings()) {
        if (!s.alwaysWritten && !(technique && technique->reads(s)) && s.isDefault(p.technique)) continue;
        switch (s.type) {
            case SettingType::Float: t[s.key] = num(p.technique.*s.floatField); break;
            case SettingType::Int: t[s.key] = p.technique.*s.intField; break;
        }
    }

    Json& h = j["height_map"];
    if (p.heightMap.file) {
        h["file"] = relativeName(*p.heightMap.file, path);
        h["channel"] = p.heightMap.channel;
        h["normalize"] = p.heightMap.normalize;
        h["invert"] = p.heightMap.invert;
    } else {
        const GeneratorSpec& g = p.heightMap.generator;
        h["generator"] = g.name;
        h[kMapSizeRange.key] = {g.width, g.height};
        // Table order, defaults filled in; keys not in the table are kept (and refused on read).
        if (const GeneratorInfo* info = findGenerator(g.name))
            for (const GeneratorParamInfo& param : info->params) {
                const auto it = g.params.find(param.key);
                const double value = it == g.params.end() ? param.defaultValue : it->second;
                // Whole-number parameters (counts, seeds) are written as JSON integers.
                const bool whole = param.integer && std::isfinite(value) && std::floor(value) == value &&
                                   std::fabs(value) < 9.0e15;
                h[param.key] = whole ? Json(static_cast<int64_t>(value)) : num(value);
            }
        for (const auto& [key, value] : g.params)
            if (!h.contains(key)) h[key] = num(value);
        h["invert"] = p.heightMap.invert;
    }

    Json& a = j["albedo"];
    if (p.albedo.file) {
        a["file"] = relativeName(*p.albedo.file, path);
    } else {
        a["generator"] = p.albedo.generator;
        a["color"] = vecJson(p.albedo.color);
    }
    if (p.normalMap) {
        Json& n = j["normal_map"];
        n["file"] = relativeName(p.normalMap->file, path);
        n["convention"] = normalConventionName(p.normalMap->convention);
    } else {
        j["normal_map"] = nullptr;
    }

    j["wrap"] = wrapName(p.wrap);
    j["effects"] = p.effects;

    if (p.light) {
        Json& l = j["light"];
        l[kDirectionRange.key] = vecJson(p.light->direction);
        l["color"] = vecJson(p.light->color);
        l[kIntensityRange.key] = num(p.light->intensity);
        l["ambient"] = num(p.light->ambient);
    } else {
        j["light"] = nullptr;
    }

    Json& m = j["mesh"];
    if (p.mesh.file)
        m["file"] = relativeName(*p.mesh.file, path);
    else
        m["kind"] = meshName(p.mesh.kind);
    m[kUvScaleRange.key] = vecJson(p.mesh.uvScale);
    m[kUvOffsetRange.key] = vecJson(p.mesh.uvOffset);
    if (!p.mesh.file) m[kSegmentsRange.key] = p.mesh.segments;

    Json& c = j["camera"];
    c[kAzimuthRange.key] = num(p.camera.azimuthDeg);
    c[kElevationRange.key] = num(p.camera.elevationDeg);
    c[kDistanceRange.key] = num(p.camera.distance);
    c[kTargetRange.key] = vecJson(p.camera.target);
    c["projection"] = kProjectionNames[p.camera.projection == Projection::Perspective ? 0 : 1];
    c[kFovRange.key] = num(p.camera.fovDeg);
    c[kOrthoHeightRange.key] = num(p.camera.orthoHeight);

    Json& r = j["render"];
    r[kRenderSizeRange.key] = {p.renderSize.x, p.renderSize.y};
    r["background"] = vecJson(p.background);

    if (p.check) {
        Json& k = j["check"];
        k["reference"] = relativeName(p.check->reference, path);
        k["renderer"] = p.check->renderer;
        k["fail_threshold"] = num(p.check->failThreshold);
        k["max_fail_fraction"] = num(p.check->maxFailFraction);
        k["max_error"] = num(p.check->maxError);
    } else {
        j["check"] = nullptr;
    }
    return j;
}

// Objects one key a line, arrays of plain values on one line: diffs of saved presets stay small.
void writeText(std::string& out, const Json& v, int indent) {
    const auto pad = [](int n) { return std::string(size_t(n), ' '); };
    const auto dump = [](const Json& x) { return x.dump(-1, ' ', false, Json::error_handler_t::replace); };
    if (v.is_object() && !v.empty()) {
        out += "{\n";
        size_t i = 0;
        for (const auto& item : v.items()) {
            out += pad(indent + 2) + dump(Json(item.key())) + ": ";
            writeText(out, item.value(), indent + 2);
            out += ++i < v.size() ? ",\n" : "\n";
        }
        out += pad(indent) + "}";
    } else if (v.is_array() &&
               std::any_of(v.begin(), v.end(), [](const Json& e) { return e.is_structured(); })) {
        out += "[\n";
        for (size_t i = 0; i < v.size(); ++i) {
            out += pad(indent + 2);
            writeText(out, v[i], indent + 2);
            out += i + 1 < v.size() ? ",\n" : "\n";
        }
        out += pad(indent) + "]";
    } else if (v.is_array()) {
        out += "[";
        for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + dump(v[i]);
        out += "]";
    } else {
        out += dump(v);
    }
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Public API: load, parse, toJson, save
// ----------------------------------------------------------------------------------------------

}  // namespace

Preset loadPreset(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw PresetError(oneLine(fmt::format("{}: cannot read: {}", path, errnoText(EISDIR))));
    const auto bytes = fs::file_size(path, ec);
    if (!ec && bytes > kMaxPresetBytes)
        throw PresetError(oneLine(fmt::format("{}: {} bytes; a preset may be at most {} bytes", path, bytes,
                                              kMaxPresetBytes)));
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw PresetError(oneLine(fmt::format("{}: cannot read: {}", path, errnoText(errno ? errno : EIO))));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw PresetError(oneLine(fmt::format("{}: cannot read: {}", path, errnoText(errno ? errno : EIO))));
    return parsePreset(text.str(), path);
}

Preset parsePreset(const std::string& jsonText, const std::string& path, bool checkFiles) {
    const Json root = parseJsonText(jsonText, path);
    return Reader(path, checkFiles).read(root);
}

std::string presetToJson(const Preset& preset, const std::string& path) {
    std::string out;
    writeText(out, toJsonTree(preset, path), 0);
    out += "\n";
    return out;
}

void savePreset(const Preset& preset, const std::string& path) {
    const std::string text = presetToJson(preset, path);
    // Never write a preset that would not load again (NaN from a caller, an unknown generator key).
    // Named files need not exist: the preset may be saved before its reference image is made.
    try {
        parsePreset(text, path, /*checkFiles=*/false);
    } catch (const PresetError& e) {
        std::string why = e.what();
        if (why.rfind(path + ": ", 0) == 0) why = why.substr(path.size() + 2);
        throw PresetError(oneLine(fmt::format("{}: not saved, the preset is invalid: {}", path, why)));
    }

    writeFileAtomically(path, text);
}

}  // namespace plab
