// Presets to and from JSON (docs/design.md "Presets", format reference in docs/presets.md): strict
// reading with one-line errors naming the file and JSON pointer, writing every field in a stable
// order, atomic saves. Keys, types and ranges come from the key table (io/preset_keys.h), which the
// schema is generated from. Files a preset names are only checked for readability; io/image_io decodes.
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
#include "io/preset_keys.h"

namespace plab {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;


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
std::string quotedList(const Names& names) {
    std::string s;
    for (const auto& n : names) {
        if (!s.empty()) s += ", ";
        s += '"';
        s += n;
        s += '"';
    }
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

    // ---- Keys through the table (io/preset_keys.h): the known keys, each key's type and range.

    // Every key of `obj` must be in `block` (its older spellings are read, not listed).
    void onlyKeys(const Json& obj, const std::string& ptr, const PresetBlock& block) const {
        onlyKeys(obj, ptr, block.keyNames(false), block.keyNames(true));
    }
    // The block's exclusive pairs (its table's messages, at the named key's path).
    void exclusivePairs(const Json& obj, const std::string& ptr, const PresetBlock& block) const {
        for (const ExclusivePair& e : block.exclusive)
            if (find(obj, e.key) && find(obj, e.other)) fail(child(ptr, e.at), e.message);
    }
    // The block's required keys that carry a message in the table (requiredMessages).
    void requiredKeys(const Json& obj, const std::string& ptr, const PresetBlock& block) const {
        for (const std::string& k : block.required)
            if (const auto m = block.requiredMessages.find(k); m != block.requiredMessages.end() && !find(obj, k))
                fail(ptr, m->second);
    }
    // The value of `key` in `obj`, checked against its row of `block`; null when absent.
    const Json* field(const Json& obj, const std::string& ptr, const PresetBlock& block, std::string_view key) const {
        const PresetKey& k = block.at(key);
        const Json* v = find(obj, k.key);
        if (v) check(k, *v, child(ptr, k.key));
        return v;
    }
    // The checks of one key's kind, with the reader's messages. Vectors and sizes are checked by
    // vec/size when converted; blocks and effect lists by their own read functions.
    void check(const PresetKey& k, const Json& v, const std::string& ptr) const {
        switch (k.kind) {
            case KeyKind::String: string(v, ptr); break;
            case KeyKind::Boolean: boolean(v, ptr); break;
            case KeyKind::Number: ranged(v, ptr, k.range); break;
            case KeyKind::Integer: whole(v, ptr, k.range); break;
            case KeyKind::Choice: choice(v, ptr, k.choices, k.what.c_str()); break;
            case KeyKind::File: fileName(v, ptr); break;
            case KeyKind::Vector:
            case KeyKind::Integers:
            case KeyKind::IndexOrName:
            case KeyKind::EffectList:
            case KeyKind::Block:
            case KeyKind::Version: break;
        }
    }
    float floatField(const Json& f) const { return static_cast<float>(f.get<double>()); }
    template <int N>
    glm::vec<N, float> vecField(const Json& v, const std::string& ptr, const PresetKey& k) const {
        const std::string vptr = child(ptr, k.key);
        const glm::vec<N, float> out = vec<N>(v, vptr, k.range, k.scalarAllowed);
        if (k.nonZero && out == glm::vec<N, float>(0.0f)) fail(vptr, "must not be zero (it is normalised)");
        return out;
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
    const PresetBlock& top = presetKeys().top;
    onlyKeys(root, "", top);
    Preset p;
    p.path = mFile;
    if (const Json* v = field(root, "", top, "$schema")) p.schema = v->get<std::string>();  // for editors
    if (const Json* v = field(root, "", top, "description")) p.description = v->get<std::string>();
    if (const Json* v = find(root, "technique")) readTechnique(*v, "/technique", p.technique);
    if (const Json* v = find(root, "height_map")) readHeightMap(*v, "/height_map", p.heightMap);
    if (const Json* v = find(root, "albedo")) readAlbedo(*v, "/albedo", p.albedo);
    if (const Json* v = find(root, "normal_map")) readNormalMap(*v, "/normal_map", p.normalMap);
    if (const Json* v = field(root, "", top, "wrap")) p.wrap = *wrapFromName(v->get<std::string>());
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

// The keys and ranges are the technique table's (core/technique_table.h, through the key table).
// `distance_volume_size` ([u, v, height] voxels, or one integer for all three) is the older
// spelling of `distance_layers`: its height is read as the layers, its u and v are checked in the
// old range [1, 256] and not used (the volume now has the map's own u, v resolution).
constexpr std::string_view kOldDistanceVolumeSize = "distance_volume_size";

void Reader::readTechnique(const Json& v, const std::string& ptr, TechniqueSettings& t) const {
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().technique;
    onlyKeys(o, ptr, block);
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
        const Json* f = field(o, ptr, block, s.key);
        if (f) s.set(t, f->get<double>());
    }
    exclusivePairs(o, ptr, block);  // distance_volume_size with distance_layers
    if (const Json* f = find(o, kOldDistanceVolumeSize)) {
        const std::string vptr = child(ptr, kOldDistanceVolumeSize);
        const ParamRange oldRange = block.at(kOldDistanceVolumeSize).range;
        const Json* layers = f;
        if (!f->is_number()) {
            if (!f->is_array() || f->size() != 3)
                fail(vptr, "expected [u, v, height] voxels or one integer, got " + shown(*f));
            for (size_t a = 0; a < 2; ++a) integer((*f)[a], child(vptr, a), oldRange);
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
        const PresetBlock& block = presetKeys().heightMapFile;
        onlyKeys(o, ptr, block);
        h.file = readableFile(*file, child(ptr, "file"));
        if (const Json* c = find(o, "channel")) {
            const PresetKey& k = block.at("channel");
            const std::string cptr = child(ptr, "channel");
            if (c->is_string()) {
                const std::string name = choice(*c, cptr, k.choices, "channel");
                h.channel = int(std::find(k.choices.begin(), k.choices.end(), name) - k.choices.begin());
            } else if (c->is_number()) {
                h.channel = integer(*c, cptr, k.range);
            } else {
                fail(cptr, fmt::format("expected a channel index {}-{} or one of {}, got {}", k.range.min,
                                       k.range.max, quotedList(k.choices), shown(*c)));
            }
        }
        if (const Json* n = field(o, ptr, block, "normalize")) h.normalize = n->get<bool>();
        if (const Json* n = field(o, ptr, block, "invert")) h.invert = n->get<bool>();
        return;
    }
    const std::string gptr = child(ptr, "generator");
    const std::string name = string(*gen, gptr);
    const GeneratorInfo* info = findGenerator(name);
    const PresetBlock* block = presetKeys().heightMapGenerator(name);
    if (!info || !block)
        fail(gptr, fmt::format("unknown generator {} (known: {})", shown(*gen), generatorNameList()));
    onlyKeys(o, ptr, *block);
    if (const Json* n = field(o, ptr, *block, "invert")) h.invert = n->get<bool>();
    h.generator.name = name;
    if (const Json* s = find(o, kMapSizeRange.key)) {
        const glm::ivec2 size = this->size(*s, child(ptr, kMapSizeRange.key), block->at(kMapSizeRange.key).range);
        h.generator.width = size.x;
        h.generator.height = size.y;
    }
    // Every parameter is stored, defaults included, so the preset says what the map is made with.
    h.generator.params.clear();
    for (const GeneratorParamInfo& param : info->params) {
        const Json* f = field(o, ptr, *block, param.key);
        h.generator.params[param.key] = f ? f->get<double>() : param.defaultValue;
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
    const PresetBlock& generated = presetKeys().albedoGenerator;
    if (file && gen) fail(ptr, "give either \"file\" or \"generator\", not both");
    if (!file && !gen)
        fail(ptr, fmt::format("needs \"file\" or \"generator\" ({})", joined(generated.at("generator").choices)));
    if (file) {
        onlyKeys(o, ptr, presetKeys().albedoFile);
        a.file = readableFile(*file, child(ptr, "file"));
        return;
    }
    // "color" is accepted with "derived" too (ignored there) so that a preset saved after switching
    // generators keeps the colour and still loads.
    onlyKeys(o, ptr, generated);
    a.generator = field(o, ptr, generated, "generator")->get<std::string>();
    if (const Json* c = find(o, "color")) a.color = vecField<3>(*c, ptr, generated.at("color"));
}

// {"file": ..., "convention": "opengl" | "directx"}, or null (none, as when absent).
void Reader::readNormalMap(const Json& v, const std::string& ptr, std::optional<NormalMapSource>& n) const {
    if (v.is_null()) {
        n.reset();
        return;
    }
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().normalMap;
    onlyKeys(o, ptr, block);
    requiredKeys(o, ptr, block);
    const Json* file = find(o, "file");
    NormalMapSource source;
    source.file = readableFile(*file, child(ptr, "file"));
    if (const Json* c = field(o, ptr, block, "convention"))
        source.convention = *normalConventionFromName(c->get<std::string>());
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
    const PresetBlock& block = presetKeys().light;
    onlyKeys(o, ptr, block);
    Light l;
    if (const Json* f = find(o, "direction")) l.direction = vecField<3>(*f, ptr, block.at("direction"));
    if (const Json* f = find(o, "color")) l.color = vecField<3>(*f, ptr, block.at("color"));
    if (const Json* f = field(o, ptr, block, "intensity")) l.intensity = floatField(*f);
    if (const Json* f = field(o, ptr, block, "ambient")) l.ambient = floatField(*f);
    light = l;
}

// `kind` (a built-in mesh) or `file` (a mesh file, loaded by loadScene: io/mesh_io.h), not both.
void Reader::readMesh(const Json& v, const std::string& ptr, MeshSettings& m) const {
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().mesh;
    onlyKeys(o, ptr, block);
    exclusivePairs(o, ptr, block);  // kind or file; segments only without a file
    if (const Json* f = find(o, "file")) m.file = readableFile(*f, child(ptr, "file"));
    if (const Json* f = field(o, ptr, block, "kind")) m.kind = *meshFromName(f->get<std::string>());
    if (const Json* f = find(o, "uv_scale")) m.uvScale = vecField<2>(*f, ptr, block.at("uv_scale"));
    if (const Json* f = find(o, "uv_offset")) m.uvOffset = vecField<2>(*f, ptr, block.at("uv_offset"));
    if (const Json* f = field(o, ptr, block, "segments")) m.segments = int(f->get<double>());
}

void Reader::readCamera(const Json& v, const std::string& ptr, Camera& c) const {
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().camera;
    onlyKeys(o, ptr, block);
    if (const Json* f = field(o, ptr, block, "azimuth_deg")) c.azimuthDeg = floatField(*f);
    if (const Json* f = field(o, ptr, block, "elevation_deg")) c.elevationDeg = floatField(*f);
    if (const Json* f = field(o, ptr, block, "distance")) c.distance = floatField(*f);
    if (const Json* f = find(o, "target")) c.target = vecField<3>(*f, ptr, block.at("target"));
    if (const Json* f = field(o, ptr, block, "projection"))
        c.projection = *projectionFromName(f->get<std::string>());  // a choice of the table: known
    if (const Json* f = field(o, ptr, block, "fov_deg")) c.fovDeg = floatField(*f);
    if (const Json* f = field(o, ptr, block, "ortho_height")) c.orthoHeight = floatField(*f);
}

void Reader::readRender(const Json& v, const std::string& ptr, Preset& p) const {
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().render;
    onlyKeys(o, ptr, block);
    if (const Json* f = find(o, "size")) p.renderSize = size(*f, child(ptr, "size"), block.at("size").range);
    if (const Json* f = find(o, "background")) p.background = vecField<3>(*f, ptr, block.at("background"));
}

void Reader::readCheck(const Json& v, const std::string& ptr, std::optional<CheckBlock>& check) const {
    if (v.is_null()) {
        check.reset();
        return;
    }
    const Json& o = object(v, ptr);
    const PresetBlock& block = presetKeys().check;
    onlyKeys(o, ptr, block);
    CheckBlock c;
    requiredKeys(o, ptr, block);
    const Json* ref = find(o, "reference");
    c.reference = fileName(*ref, child(ptr, "reference"));  // may not exist yet: replay --update makes it
    if (const Json* f = field(o, ptr, block, "renderer")) c.renderer = f->get<std::string>();
    if (const Json* f = field(o, ptr, block, "fail_threshold")) c.failThreshold = f->get<double>();
    if (const Json* f = field(o, ptr, block, "max_fail_fraction")) c.maxFailFraction = f->get<double>();
    if (const Json* f = field(o, ptr, block, "max_error")) c.maxError = f->get<double>();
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
    // Every key is spelled once, in the reader's key table (io/preset_keys.h): keyOf() returns the
    // table's name, and a key the table lacks throws (std::logic_error), which every save in the
    // tests would hit.
    const PresetKeyTable& keys = presetKeys();
    const auto keyOf = [](const PresetBlock& block, std::string_view name) -> const std::string& {
        return block.at(name).key;
    };
    Json j;
    j[keyOf(keys.top, "plab_preset")] = kPresetVersion;
    if (!p.schema.empty()) j[keyOf(keys.top, "$schema")] = p.schema;
    j[keyOf(keys.top, "description")] = p.description;

    Json& t = j[keyOf(keys.top, "technique")];
    t[keyOf(keys.technique, "name")] = techniqueName(p.technique.kind);
    // In the table's order. A key that is not alwaysWritten (the structure techniques' own) is
    // written for the technique that reads it, or when it differs from the default (so that nothing
    // a user set is lost, and older presets keep their text).
    const TechniqueInfo* technique = findTechnique(p.technique.kind);
    for (const SettingInfo& s : techniqueSettings()) {
        if (!s.alwaysWritten && !(technique && technique->reads(s)) && s.isDefault(p.technique)) continue;
        if (s.offAtZero && s.isDefault(p.technique)) continue;  // a footprint limit, written only when on
        switch (s.type) {
            case SettingType::Float: t[s.key] = num(p.technique.*s.floatField); break;
            case SettingType::Int: t[s.key] = p.technique.*s.intField; break;
        }
    }

    Json& h = j[keyOf(keys.top, "height_map")];
    if (p.heightMap.file) {
        h[keyOf(keys.heightMapFile, "file")] = relativeName(*p.heightMap.file, path);
        h[keyOf(keys.heightMapFile, "channel")] = p.heightMap.channel;
        h[keyOf(keys.heightMapFile, "normalize")] = p.heightMap.normalize;
        h[keyOf(keys.heightMapFile, "invert")] = p.heightMap.invert;
    } else {
        const GeneratorSpec& g = p.heightMap.generator;
        // "generator", "size" and "invert" are in every generator's block; an unknown generator
        // (refused on read) is written with the first one's spelling of them.
        const PresetBlock& gen = *keys.heightMapGenerator(findGenerator(g.name) ? g.name : generators().front().name);
        h[keyOf(gen, "generator")] = g.name;
        h[keyOf(gen, kMapSizeRange.key)] = {g.width, g.height};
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
        h[keyOf(gen, "invert")] = p.heightMap.invert;
    }

    Json& a = j[keyOf(keys.top, "albedo")];
    if (p.albedo.file) {
        a[keyOf(keys.albedoFile, "file")] = relativeName(*p.albedo.file, path);
    } else {
        a[keyOf(keys.albedoGenerator, "generator")] = p.albedo.generator;
        a[keyOf(keys.albedoGenerator, "color")] = vecJson(p.albedo.color);
    }
    if (p.normalMap) {
        Json& n = j[keyOf(keys.top, "normal_map")];
        n[keyOf(keys.normalMap, "file")] = relativeName(p.normalMap->file, path);
        n[keyOf(keys.normalMap, "convention")] = normalConventionName(p.normalMap->convention);
    } else {
        j[keyOf(keys.top, "normal_map")] = nullptr;
    }

    j[keyOf(keys.top, "wrap")] = wrapName(p.wrap);
    j[keyOf(keys.top, "effects")] = p.effects;

    if (p.light) {
        Json& l = j[keyOf(keys.top, "light")];
        l[keyOf(keys.light, "direction")] = vecJson(p.light->direction);
        l[keyOf(keys.light, "color")] = vecJson(p.light->color);
        l[keyOf(keys.light, kIntensityRange.key)] = num(p.light->intensity);
        l[keyOf(keys.light, "ambient")] = num(p.light->ambient);
    } else {
        j[keyOf(keys.top, "light")] = nullptr;
    }

    Json& m = j[keyOf(keys.top, "mesh")];
    if (p.mesh.file)
        m[keyOf(keys.mesh, "file")] = relativeName(*p.mesh.file, path);
    else
        m[keyOf(keys.mesh, "kind")] = meshName(p.mesh.kind);
    m[keyOf(keys.mesh, kUvScaleRange.key)] = vecJson(p.mesh.uvScale);
    m[keyOf(keys.mesh, kUvOffsetRange.key)] = vecJson(p.mesh.uvOffset);
    if (!p.mesh.file) m[keyOf(keys.mesh, kSegmentsRange.key)] = p.mesh.segments;

    Json& c = j[keyOf(keys.top, "camera")];
    c[keyOf(keys.camera, kAzimuthRange.key)] = num(p.camera.azimuthDeg);
    c[keyOf(keys.camera, kElevationRange.key)] = num(p.camera.elevationDeg);
    c[keyOf(keys.camera, kDistanceRange.key)] = num(p.camera.distance);
    c[keyOf(keys.camera, "target")] = vecJson(p.camera.target);
    c[keyOf(keys.camera, "projection")] = projectionName(p.camera.projection);
    c[keyOf(keys.camera, kFovRange.key)] = num(p.camera.fovDeg);
    c[keyOf(keys.camera, kOrthoHeightRange.key)] = num(p.camera.orthoHeight);

    Json& r = j[keyOf(keys.top, "render")];
    r[keyOf(keys.render, kRenderSizeRange.key)] = {p.renderSize.x, p.renderSize.y};
    r[keyOf(keys.render, "background")] = vecJson(p.background);

    if (p.check) {
        Json& k = j[keyOf(keys.top, "check")];
        k[keyOf(keys.check, "reference")] = relativeName(p.check->reference, path);
        k[keyOf(keys.check, "renderer")] = p.check->renderer;
        k[keyOf(keys.check, "fail_threshold")] = num(p.check->failThreshold);
        k[keyOf(keys.check, "max_fail_fraction")] = num(p.check->maxFailFraction);
        k[keyOf(keys.check, "max_error")] = num(p.check->maxError);
    } else {
        j[keyOf(keys.top, "check")] = nullptr;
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
