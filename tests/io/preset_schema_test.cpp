// docs/preset.schema.json against the reader it is generated from (io/preset_keys.h): the committed
// file is what the code generates; every shipped preset, the writer's output and a table of edge
// cases the reader accepts are valid under it (python3-jsonschema, one process for all); and the
// schema refuses every bad preset of the reader's table (bad_presets.h) except the cases listed in
// kReaderOnly, each with the reader check no JSON Schema can make.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bad_presets.h"
#include "core/generators.h"
#include "core/technique_table.h"
#include "io/preset_io.h"
#include "io/preset_keys.h"
#include "test_paths.h"

namespace plab {
namespace {

namespace fs = std::filesystem;

const fs::path kSchemaFile = fs::path(PLAB_SOURCE_DIR) / "docs" / "preset.schema.json";

// Bad presets the reader refuses and the schema cannot: name -> the reader check it needs.
const std::map<std::string, std::string> kReaderOnly = {
    {"syntax_error_line_col", "JSON syntax (a schema sees parsed JSON)"},
    {"truncated", "JSON syntax"},
    {"trailing_comma", "JSON syntax"},
    {"duplicate_key", "repeated keys (JSON parsers keep one of them)"},
    {"duplicate_top_key", "repeated keys"},
    {"nested_too_deep", "nesting depth (Python's parser gives up too, but no schema says so)"},
    {"nested_objects_too_deep", "nesting depth"},
    {"missing_height_file", "the file must exist"},
    {"missing_albedo_file", "the file must exist"},
    {"missing_normal_file", "the file must exist"},
    {"height_file_is_directory", "the file must be readable"},
};

// Good presets at the edges of what the reader accepts: the schema must accept them too.
struct GoodCase {
    std::string name;
    std::string json;
};
std::vector<GoodCase> goodCases() {
    const auto v1 = [](const std::string& rest) { return R"({"plab_preset": 1, )" + rest + "}"; };
    return {
        {"version_only", R"({"plab_preset": 1})"},
        {"version_as_float", R"({"plab_preset": 1.0})"},
        {"schema_key", v1(R"("$schema": "../docs/preset.schema.json")")},
        {"integer_as_float", v1(R"("technique": {"max_steps": 32.0})")},
        {"scalar_uv_scale", v1(R"("mesh": {"uv_scale": 4, "uv_offset": 0.5})")},
        {"channel_name", v1(R"("height_map": {"file": "h.png", "channel": "a", "invert": true})")},
        {"channel_index", v1(R"("height_map": {"file": "h.png", "channel": 3, "normalize": true})")},
        {"map_size_scalar", v1(R"("height_map": {"generator": "noise", "size": 64, "octaves": 3})")},
        {"render_size_pair", v1(R"("render": {"size": [640, 360]})")},
        {"no_light_no_check", v1(R"("light": null, "check": null)")},
        {"no_effects", v1(R"("effects": [])")},
        {"one_debug_view", v1(R"("effects": ["lod_fade", "debug_uv"])")},
        {"old_volume_scalar", v1(R"("technique": {"distance_volume_size": 16})")},
        {"old_volume_triple", v1(R"("technique": {"distance_volume_size": [64, 64, 16]})")},
        {"derived_with_color", v1(R"("albedo": {"generator": "derived", "color": [1, 0, 0]})")},
        {"albedo_file", v1(R"("albedo": {"file": "a.png"})")},
        {"check_minimal", v1(R"("check": {"reference": "r.png"})")},
        {"light_partial", v1(R"("light": {"direction": [0, 0, 1], "intensity": 2})")},
        {"camera_ortho", v1(R"("camera": {"projection": "orthographic", "ortho_height": 2})")},
        {"normal_map_file", v1(R"("normal_map": {"file": "n.png", "convention": "directx"})")},
        {"normal_map_minimal", v1(R"("normal_map": {"file": "n.png"})")},
        {"no_normal_map", v1(R"("normal_map": null)")},
        {"mesh_file", v1(R"("mesh": {"file": "m.glb", "uv_scale": 2, "uv_offset": [0, 0.5]})")},
    };
}

struct Verdict {
    std::string state;  // valid, invalid, unparsed
    std::string message;
};

// Validates every file in one process of Debian's python3 (/usr/bin/python3, which python3-jsonschema
// installs for; each start costs ~0.1 s); path -> verdict.
std::map<std::string, Verdict> validate(const std::vector<fs::path>& files, const fs::path& dir) {
    const fs::path manifest = dir / "manifest.txt";
    {
        std::ofstream m(manifest);
        for (const auto& f : files) m << f.string() << "\n";
    }
    const fs::path out = dir / "verdicts.txt";
    const std::string cmd = "/usr/bin/python3 -s " + std::string(PLAB_SOURCE_DIR) + "/tests/io/validate_schema.py " +
                            kSchemaFile.string() + " " + manifest.string() + " > " + out.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(status, 0) << cmd << "\n" << test::readFile(out);
    std::map<std::string, Verdict> verdicts;
    std::istringstream lines(test::readFile(out));
    std::string line;
    while (std::getline(lines, line)) {
        const size_t a = line.find('\t');
        if (a == std::string::npos) continue;
        const size_t b = line.find('\t', a + 1);
        const std::string path = line.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
        verdicts[path] = {line.substr(0, a), b == std::string::npos ? "" : line.substr(b + 1)};
    }
    return verdicts;
}

fs::path writeDoc(const fs::path& dir, const std::string& name, const std::string& text) {
    const fs::path file = dir / (name + ".json");
    std::ofstream(file, std::ios::binary) << text;
    return file;
}

TEST(PresetSchema, CommittedFileIsWhatTheCodeGenerates) {
    const std::string committed = test::readFile(kSchemaFile);
    ASSERT_FALSE(committed.empty()) << kSchemaFile;
    EXPECT_EQ(committed, presetSchemaText())
        << "docs/preset.schema.json is stale: run `plab schema -o docs/preset.schema.json`";
}

TEST(PresetSchema, EveryKeyTheReaderKnowsIsInTheTable) {
    // The technique block lists every setting of the technique table, and each generator's block
    // every parameter of the generator table: the schema cannot miss a key the reader reads.
    const PresetKeyTable& keys = presetKeys();
    for (const SettingInfo& s : techniqueSettings()) EXPECT_NE(keys.technique.find(s.key), nullptr) << s.key;
    for (const GeneratorInfo& g : generators()) {
        const PresetBlock* block = keys.heightMapGenerator(g.name);
        ASSERT_NE(block, nullptr) << g.name;
        for (const GeneratorParamInfo& p : g.params) EXPECT_NE(block->find(p.key), nullptr) << g.name << "." << p.key;
    }
    EXPECT_FALSE(readerOnlyChecks().empty());
}

// One python3 run for all three directions of agreement.
TEST(PresetSchema, AgreesWithTheReader) {
    const fs::path dir = test::scratchDir("preset_schema", "agrees");
    std::vector<fs::path> files;

    // Shipped presets, as they are.
    std::vector<fs::path> shipped;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(PLAB_SOURCE_DIR) / "presets"))
        if (e.path().extension() == ".json") shipped.push_back(e.path());
    ASSERT_GE(shipped.size(), 20u);
    files.insert(files.end(), shipped.begin(), shipped.end());

    // The writer's output for every technique and every generator (all keys written).
    std::vector<fs::path> written;
    for (const TechniqueInfo& t : techniques())
        for (const GeneratorInfo& g : generators()) {
            Preset p;
            p.technique.kind = t.kind;
            p.heightMap.generator.name = g.name;
            for (const GeneratorParamInfo& param : g.params) p.heightMap.generator.params[param.key] = param.defaultValue;
            p.check = CheckBlock{};
            p.check->reference = (dir / "ref.png").string();
            const std::string path = (dir / (std::string(t.name) + "_" + g.name + ".json")).string();
            written.push_back(writeDoc(dir, std::string("written_") + t.name + "_" + g.name, presetToJson(p, path)));
        }
    files.insert(files.end(), written.begin(), written.end());

    // Edge cases the reader accepts.
    std::vector<std::pair<std::string, fs::path>> good;
    for (const GoodCase& c : goodCases()) {
        const fs::path f = writeDoc(dir, "good_" + c.name, c.json);
        EXPECT_NO_THROW(parsePreset(c.json, f.string(), /*checkFiles=*/false)) << c.name;
        good.emplace_back(c.name, f);
        files.push_back(f);
    }

    // The reader's bad presets.
    std::vector<std::pair<BadCase, fs::path>> bad;
    for (const BadCase& c : badCases()) {
        const fs::path f = writeDoc(dir, "bad_" + c.name, c.json);
        bad.emplace_back(c, f);
        files.push_back(f);
    }

    const std::map<std::string, Verdict> verdicts = validate(files, dir);
    auto verdict = [&](const fs::path& f) {
        const auto it = verdicts.find(f.string());
        return it == verdicts.end() ? Verdict{"missing", "no verdict"} : it->second;
    };
    for (const fs::path& f : shipped) EXPECT_EQ(verdict(f).state, "valid") << f << ": " << verdict(f).message;
    for (const fs::path& f : written) EXPECT_EQ(verdict(f).state, "valid") << f << ": " << verdict(f).message;
    for (const auto& [name, f] : good) EXPECT_EQ(verdict(f).state, "valid") << name << ": " << verdict(f).message;

    std::set<std::string> readerOnlySeen;
    for (const auto& [c, f] : bad) {
        const Verdict v = verdict(f);
        if (const auto it = kReaderOnly.find(c.name); it != kReaderOnly.end()) {
            // Listed as beyond the schema: it must really pass it (or not parse), or the list is stale.
            EXPECT_NE(v.state, "invalid") << c.name << " is listed as reader-only (" << it->second
                                          << ") but the schema refuses it: " << v.message;
            readerOnlySeen.insert(c.name);
        } else {
            EXPECT_EQ(v.state, "invalid") << c.name << ": the reader refuses it (" << c.expected
                                          << ") but the schema says " << v.state << " " << v.message;
        }
    }
    for (const auto& [name, why] : kReaderOnly) EXPECT_TRUE(readerOnlySeen.count(name)) << name << " not in the table";
}

TEST(PresetSchema, ReaderAcceptsTheSchemaKeyAndNothingElseUnknown) {
    const Preset p = parsePreset(R"({"plab_preset": 1, "$schema": "../docs/preset.schema.json"})", "p.json", false);
    EXPECT_EQ(p.technique.kind, Preset{}.technique.kind);
    EXPECT_THROW(parsePreset(R"({"plab_preset": 1, "$schema": 3})", "p.json", false), PresetError);
    EXPECT_THROW(parsePreset(R"({"plab_preset": 1, "$id": "x"})", "p.json", false), PresetError);
}

}  // namespace
}  // namespace plab
