// Presets to and from JSON (io/preset_io): a table of bad presets and the one-line message each
// must give, defaults, round trips, relative paths and atomic saves. Files are written under
// PLAB_TEST_OUTPUT_DIR/preset_io/<test name>; nothing here renders or decodes images.
#include "io/atomic_file.h"
#include "io/preset_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bad_presets.h"
#include "core/generators.h"
#include "test_paths.h"

namespace plab {
namespace {

namespace fs = std::filesystem;
using plab::test::entries;
using plab::test::readFile;

// A fresh directory for the running test (ctest runs tests as parallel processes: one each).
fs::path testDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
        if (c == '/') c = '_';
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "preset_io" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeFile(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << path;
}

// The params a parsed preset holds for a generator: its whole table, defaults filled in.
std::map<std::string, double> defaultParams(const std::string& generator) {
    std::map<std::string, double> params;
    const GeneratorInfo* info = findGenerator(generator);
    EXPECT_NE(info, nullptr) << generator;
    if (info)
        for (const GeneratorParamInfo& p : info->params) params[p.key] = p.defaultValue;
    return params;
}

void expectSamePreset(const Preset& a, const Preset& b) {
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.description, b.description);
    EXPECT_EQ(a.technique.kind, b.technique.kind);
    EXPECT_EQ(a.technique.heightScale, b.technique.heightScale);
    EXPECT_EQ(a.technique.referencePlane, b.technique.referencePlane);
    EXPECT_EQ(a.technique.minSteps, b.technique.minSteps);
    EXPECT_EQ(a.technique.maxSteps, b.technique.maxSteps);
    EXPECT_EQ(a.technique.refineSteps, b.technique.refineSteps);
    EXPECT_EQ(a.heightMap.file, b.heightMap.file);
    EXPECT_EQ(a.heightMap.channel, b.heightMap.channel);
    EXPECT_EQ(a.heightMap.normalize, b.heightMap.normalize);
    EXPECT_EQ(a.heightMap.invert, b.heightMap.invert);
    EXPECT_EQ(a.heightMap.generator.name, b.heightMap.generator.name);
    EXPECT_EQ(a.heightMap.generator.width, b.heightMap.generator.width);
    EXPECT_EQ(a.heightMap.generator.height, b.heightMap.generator.height);
    EXPECT_EQ(a.heightMap.generator.params, b.heightMap.generator.params);
    EXPECT_EQ(a.albedo.generator, b.albedo.generator);
    EXPECT_EQ(a.albedo.file, b.albedo.file);
    EXPECT_EQ(a.albedo.color, b.albedo.color);
    ASSERT_EQ(a.normalMap.has_value(), b.normalMap.has_value());
    if (a.normalMap) {
        EXPECT_EQ(a.normalMap->file, b.normalMap->file);
        EXPECT_EQ(a.normalMap->convention, b.normalMap->convention);
    }
    EXPECT_EQ(a.wrap, b.wrap);
    EXPECT_EQ(a.effects, b.effects);
    ASSERT_EQ(a.light.has_value(), b.light.has_value());
    if (a.light) {
        EXPECT_EQ(a.light->direction, b.light->direction);
        EXPECT_EQ(a.light->color, b.light->color);
        EXPECT_EQ(a.light->intensity, b.light->intensity);
        EXPECT_EQ(a.light->ambient, b.light->ambient);
    }
    EXPECT_EQ(a.mesh.kind, b.mesh.kind);
    EXPECT_EQ(a.mesh.uvScale, b.mesh.uvScale);
    EXPECT_EQ(a.mesh.uvOffset, b.mesh.uvOffset);
    EXPECT_EQ(a.mesh.segments, b.mesh.segments);
    EXPECT_EQ(a.camera.azimuthDeg, b.camera.azimuthDeg);
    EXPECT_EQ(a.camera.elevationDeg, b.camera.elevationDeg);
    EXPECT_EQ(a.camera.distance, b.camera.distance);
    EXPECT_EQ(a.camera.target, b.camera.target);
    EXPECT_EQ(a.camera.projection, b.camera.projection);
    EXPECT_EQ(a.camera.fovDeg, b.camera.fovDeg);
    EXPECT_EQ(a.camera.orthoHeight, b.camera.orthoHeight);
    EXPECT_EQ(a.renderSize, b.renderSize);
    EXPECT_EQ(a.background, b.background);
    ASSERT_EQ(a.check.has_value(), b.check.has_value());
    if (a.check) {
        EXPECT_EQ(a.check->reference, b.check->reference);
        EXPECT_EQ(a.check->renderer, b.check->renderer);
        EXPECT_EQ(a.check->failThreshold, b.check->failThreshold);
        EXPECT_EQ(a.check->maxFailFraction, b.check->maxFailFraction);
        EXPECT_EQ(a.check->maxError, b.check->maxError);
    }
}

// The message of the PresetError `f` throws, or "" (with a failure) when it throws none.
template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const PresetError& e) {
        return e.what();
    } catch (const WriteError& e) {  // saves: the file could not be written
        return e.what();
    }
    ADD_FAILURE() << "no PresetError or WriteError thrown";
    return "";
}

// ----------------------------------------------------------------------------------------------
// Bad presets: each must be refused with one line "<file>: ..." containing `expected`.
// ----------------------------------------------------------------------------------------------

std::string v1(const std::string& rest) {
    return R"({"plab_preset": 1, )" + rest + "}";
}

}  // namespace

// Shared with tests/io/preset_schema_test.cpp (bad_presets.h): the schema must refuse these too.
std::vector<BadCase> badCases() {
    std::vector<BadCase> cases = {
        // Syntax and the version.
        {"syntax_error_line_col", "{\n  \"plab_preset\": 1,\n  \"wrap\": repeat\n}",
         "line 3, column 11: JSON syntax error"},
        {"truncated", R"({"plab_preset": 1, "technique": {)", "unexpected end of input"},
        {"trailing_comma", "{\"plab_preset\": 1,\n}", "line 2, column 1: JSON syntax error"},
        {"number_beyond_double", "{\"plab_preset\": 1,\n \"technique\": {\"height_scale\": 1e400}}",
         "line 2, column 32: number 1e400 is too large to represent"},
        {"duplicate_key", v1(R"("technique": {"max_steps": 8, "max_steps": 16})"),
         "/technique/max_steps: duplicate key"},
        {"duplicate_top_key", R"({"plab_preset": 1, "plab_preset": 1})", "/plab_preset: duplicate key"},
        {"top_not_object", "[1, 2]", "expected a JSON object"},
        {"missing_version", R"({"technique": {"name": "pom"}})", "\"plab_preset\" is missing"},
        {"future_version", R"({"plab_preset": 2})",
         "plab_preset 2 is newer than this build understands (1): update plab"},
        {"version_zero", R"({"plab_preset": 0})", "no older format exists"},
        {"version_negative", R"({"plab_preset": -3})", "plab_preset -3 is not a format version"},
        {"version_string", R"({"plab_preset": "1"})",
         "/plab_preset: expected an integer format version, got \"1\""},
        {"version_fraction", R"({"plab_preset": 1.5})",
         "/plab_preset: expected an integer format version, got 1.5"},
        // Unknown keys, at every level.
        {"unknown_top_key", v1(R"("colour": [1, 0, 0])"),
         "/colour: unknown key (known: plab_preset, description,"},
        {"unknown_key_escaped", v1(R"("a/b~c": 1)"), "/a~1b~0c: unknown key"},
        {"unknown_technique_key", v1(R"("technique": {"heightscale": 0.1})"),
         "/technique/heightscale: unknown key (known: name, height_scale, reference_plane, min_steps, "
         "max_steps, refine_steps, cone_steps, distance_steps, distance_layers, maxmip_steps, layers_per_px, maxmip_lod_px, filter_reads); did you mean "
         "\"height_scale\"?"},
        {"unknown_camera_key", v1(R"("camera": {"fov": 40})"),
         "/camera/fov: unknown key (known: azimuth_deg, elevation_deg, distance, target, projection, "
         "fov_deg, "
         "ortho_height); did you mean \"fov_deg\"?"},
        {"unknown_light_key", v1(R"("light": {"position": [0, 0, 1]})"),
         "/light/position: unknown key (known: "},
        {"unknown_mesh_key", v1(R"("mesh": {"subdivisions": 4})"),
         "/mesh/subdivisions: unknown key (known: kind,"},
        {"unknown_render_key", v1(R"("render": {"width": 4})"),
         "/render/width: unknown key (known: size, background)"},
        {"unknown_check_key", v1(R"("check": {"reference": "r.png", "tolerance": 0.1})"),
         "/check/tolerance: unknown key (known: reference,"},
        {"unknown_albedo_key", v1(R"("albedo": {"generator": "derived", "tint": 1})"),
         "/albedo/tint: unknown key"},
        {"unknown_height_file_key", v1(R"("height_map": {"file": "relief.png", "size": 4})"),
         "/height_map/size: unknown key (known: file, channel, normalize, invert)"},
        {"channel_with_generator", v1(R"("height_map": {"generator": "bricks", "channel": 1})"),
         "/height_map/channel: unknown key (known: generator, size, "},
        {"unknown_generator_param", v1(R"("height_map": {"generator": "bricks", "wobble": 1})"),
         "/height_map/wobble: unknown key (known: generator, size, "},
        // Wrong types.
        {"technique_not_object", v1(R"("technique": "pom")"), "/technique: expected an object, got \"pom\""},
        {"height_scale_string", v1(R"("technique": {"height_scale": "big"})"),
         "/technique/height_scale: expected a number, got \"big\""},
        {"height_scale_null", v1(R"("technique": {"height_scale": null})"),
         "/technique/height_scale: expected a number, got null"},
        {"max_steps_word", v1(R"("technique": {"max_steps": "ten"})"),
         "/technique/max_steps: expected an integer, got \"ten\""},
        {"max_steps_fraction", v1(R"("technique": {"max_steps": 3.5})"),
         "/technique/max_steps: expected an integer, got 3.5"},
        {"description_number", v1(R"("description": 5)"), "/description: expected a string, got 5"},
        {"effects_not_array", v1(R"("effects": "lighting")"), "/effects: expected an array of effect names"},
        {"effect_number", v1(R"("effects": ["lighting", 3])"), "/effects/1: expected a string, got 3"},
        {"normalize_string", v1(R"("height_map": {"file": "relief.png", "normalize": "yes"})"),
         "/height_map/normalize: expected true or false, got \"yes\""},
        {"invert_number", v1(R"("height_map": {"generator": "noise", "invert": 1})"),
         "/height_map/invert: expected true or false, got 1"},
        {"direction_short", v1(R"("light": {"direction": [0, 1]})"),
         "/light/direction: expected 3 numbers, got 2"},
        {"direction_scalar", v1(R"("light": {"direction": 1})"),
         "/light/direction: expected an array of 3 numbers"},
        {"render_size_string", v1(R"("render": {"size": "512x512"})"),
         "/render/size: expected [width, height]"},
        {"light_string", v1(R"("light": "sun")"), "/light: expected an object, got \"sun\""},
        // Out of range.
        {"height_scale_negative", v1(R"("technique": {"height_scale": -1})"),
         "/technique/height_scale: -1 is outside [0, 10]"},
        {"height_scale_huge", v1(R"("technique": {"height_scale": 1e308})"),
         "/technique/height_scale: 1e+308 is outside [0, 10]"},
        {"reference_plane_above", v1(R"("technique": {"reference_plane": 1.5})"),
         "/technique/reference_plane: 1.5 is outside [0, 1]"},
        {"max_steps_over_cap", v1(R"("technique": {"max_steps": 300})"),
         "/technique/max_steps: 300 is outside [1, 256]"},
        {"min_steps_zero", v1(R"("technique": {"min_steps": 0})"),
         "/technique/min_steps: 0 is outside [1, 256]"},
        {"refine_steps_over_cap", v1(R"("technique": {"refine_steps": 33})"),
         "/technique/refine_steps: 33 is outside [0, 32]"},
        {"distance_layers_zero", v1(R"("technique": {"distance_layers": 0})"),
         "/technique/distance_layers: 0 is outside [1, 256]"},
        {"distance_layers_fraction", v1(R"("technique": {"distance_layers": 16.5})"),
         "/technique/distance_layers: expected an integer, got 16.5"},
        // The older spelling of distance_layers: [u, v, height] or one integer, its u and v checked.
        {"old_volume_size_and_layers", v1(R"("technique": {"distance_layers": 16, "distance_volume_size": [8, 8, 8]})"),
         "/technique/distance_volume_size: the older spelling of \"distance_layers\" (its height count); give one "
         "of them"},
        {"old_volume_size_short", v1(R"("technique": {"distance_volume_size": [64, 64]})"),
         "/technique/distance_volume_size: expected [u, v, height] voxels or one integer, got [64,64]"},
        {"old_volume_size_u", v1(R"("technique": {"distance_volume_size": [0, 64, 16]})"),
         "/technique/distance_volume_size/0: 0 is outside [1, 256]"},
        {"old_volume_size_height", v1(R"("technique": {"distance_volume_size": [64, 64, 300]})"),
         "/technique/distance_volume_size/2: 300 is outside [1, 256]"},
        {"old_volume_size_scalar", v1(R"("technique": {"distance_volume_size": 0.5})"),
         "/technique/distance_volume_size: expected an integer, got 0.5"},
        {"light_zero_direction", v1(R"("light": {"direction": [0, 0, 0]})"),
         "/light/direction: must not be zero"},
        {"light_direction_huge", v1(R"("light": {"direction": [1e300, 0, 1]})"),
         "/light/direction/0: 1e+300 is outside [-1000000, 1000000]"},
        {"light_color_over_one", v1(R"("light": {"color": [1, 1.5, 1]})"),
         "/light/color/1: 1.5 is outside [0, 1]"},
        {"light_intensity", v1(R"("light": {"intensity": 101})"),
         "/light/intensity: 101 is outside [0, 100]"},
        {"ambient_negative", v1(R"("light": {"ambient": -0.1})"), "/light/ambient: -0.1 is outside [0, 1]"},
        {"segments_too_few", v1(R"("mesh": {"segments": 2})"), "/mesh/segments: 2 is outside [3, 1024]"},
        {"uv_scale_zero", v1(R"("mesh": {"uv_scale": 0})"), "/mesh/uv_scale: 0 is outside [0.001, 65536]"},
        {"uv_offset_far", v1(R"("mesh": {"uv_offset": [0, 2e6]})"),
         "/mesh/uv_offset/1: 2000000.0 is outside"},
        {"fov_too_wide", v1(R"("camera": {"fov_deg": 180})"), "/camera/fov_deg: 180 is outside [1, 170]"},
        {"elevation_beyond_pole", v1(R"("camera": {"elevation_deg": 91})"),
         "/camera/elevation_deg: 91 is outside [-90, 90]"},
        {"distance_zero", v1(R"("camera": {"distance": 0})"), "/camera/distance: 0 is outside [0.05, 1000]"},
        {"render_size_zero", v1(R"("render": {"size": [0, 10]})"), "/render/size/0: 0 is outside [1, 8192]"},
        {"background_negative", v1(R"("render": {"background": [0, -1, 0]})"),
         "/render/background/1: -1 is outside [0, 1]"},
        {"map_size_too_big", v1(R"("height_map": {"generator": "bumps", "size": 5000})"),
         "/height_map/size: 5000 is outside [1, 4096]"},
        {"channel_index", v1(R"("height_map": {"file": "relief.png", "channel": 4})"),
         "/height_map/channel: 4 is outside [0, 3]"},
        {"fail_threshold", v1(R"("check": {"reference": "r.png", "fail_threshold": 2})"),
         "/check/fail_threshold: 2 is outside [0, 1]"},
        // Bad names.
        {"unknown_technique", v1(R"("technique": {"name": "pomm"})"),
         "/technique/name: unknown technique \"pomm\" (known: flat, parallax, offset_limited, steep, pom,"},
        {"unknown_wrap", v1(R"("wrap": "mirror")"),
         "/wrap: unknown wrap mode \"mirror\" (known: repeat, clamp)"},
        {"unknown_effect", v1(R"("effects": ["shadows"])"),
         "/effects/0: unknown effect \"shadows\" (known: lighting,"},
        {"duplicate_effect", v1(R"("effects": ["lighting", "self_shadow", "lighting"])"),
         "/effects/2: effect \"lighting\" is listed twice"},
        {"two_debug_views", v1(R"("effects": ["debug_steps", "lighting", "debug_uv"])"),
         "/effects/2: \"debug_uv\": only one debug view per scene (already \"debug_steps\")"},
        {"debug_error_refused", v1(R"("effects": ["debug_error"])"),
         "/effects/0: \"debug_error\" is not a GPU view: error needs the exact hit B"},
        {"unknown_mesh", v1(R"("mesh": {"kind": "cube"})"),
         "/mesh/kind: unknown mesh kind \"cube\" (known: plane, sphere)"},
        {"mesh_file_and_kind", v1(R"("mesh": {"file": "m.obj", "kind": "plane"})"),
         "/mesh/kind: give either \"kind\" (plane, sphere) or \"file\", not both"},
        {"mesh_file_and_segments", v1(R"("mesh": {"file": "m.obj", "segments": 8})"),
         "/mesh/segments: applies to the sphere, not to a mesh file"},
        {"mesh_file_empty", v1(R"("mesh": {"file": ""})"), "/mesh/file: expected a file name"},
        {"unknown_projection", v1(R"("camera": {"projection": "fisheye"})"),
         "/camera/projection: unknown projection"},
        {"unknown_generator", v1(R"("height_map": {"generator": "brick"})"),
         "/height_map/generator: unknown generator \"brick\" (known: bricks,"},
        {"unknown_albedo_generator", v1(R"("albedo": {"generator": "checker"})"),
         "/albedo/generator: unknown albedo generator \"checker\" (known: derived, constant)"},
        {"unknown_channel_name", v1(R"("height_map": {"file": "relief.png", "channel": "x"})"),
         "/height_map/channel: unknown channel \"x\" (known: r, g, b, a)"},
        // Structure.
        {"height_map_both", v1(R"("height_map": {"file": "relief.png", "generator": "bumps"})"),
         "/height_map: give either \"file\" or \"generator\", not both"},
        {"height_map_neither", v1(R"("height_map": {"channel": 0})"), "/height_map: needs \"file\""},
        {"albedo_both", v1(R"("albedo": {"file": "albedo.png", "generator": "derived"})"),
         "/albedo: give either"},
        {"check_without_reference", v1(R"("check": {"renderer": "llvmpipe"})"),
         "/check: needs \"reference\""},
        {"empty_file_name", v1(R"("height_map": {"file": ""})"), "/height_map/file: expected a file name"},
        // Files the preset names (relative to its directory, which holds relief.png and albedo.png).
        {"missing_height_file", v1(R"("height_map": {"file": "nowhere.png"})"),
         "/height_map/file: cannot read \"@DIR@/nowhere.png\": No such file or directory"},
        {"missing_albedo_file", v1(R"("albedo": {"file": "maps/nowhere.png"})"),
         "/albedo/file: cannot read \"@DIR@/maps/nowhere.png\": No such file or directory"},
        {"height_file_is_directory", v1(R"("height_map": {"file": "."})"),
         "/height_map/file: cannot read \"@DIR@/\": Is a directory"},
        // normal_map: {"file": ..., "convention": "opengl" | "directx"} or null.
        {"missing_normal_file", v1(R"("normal_map": {"file": "maps/nowhere_normal.png"})"),
         "/normal_map/file: cannot read \"@DIR@/maps/nowhere_normal.png\": No such file or directory"},
        {"normal_file_not_a_string", v1(R"("normal_map": {"file": 3})"), "/normal_map/file: expected a string, got 3"},
        {"normal_file_empty", v1(R"("normal_map": {"file": ""})"), "/normal_map/file: expected a file name"},
        {"normal_map_without_file", v1(R"("normal_map": {"convention": "opengl"})"),
         "/normal_map: needs \"file\""},
        {"normal_map_not_an_object", v1(R"("normal_map": "albedo.png")"), "/normal_map: expected an object"},
        {"normal_convention_unknown", v1(R"("normal_map": {"file": "albedo.png", "convention": "vulkan"})"),
         "/normal_map/convention: unknown normal map convention \"vulkan\" (known: opengl, directx)"},
        {"normal_convention_not_a_string", v1(R"("normal_map": {"file": "albedo.png", "convention": true})"),
         "/normal_map/convention: expected a string, got true"},
        {"normal_map_unknown_key", v1(R"("normal_map": {"file": "albedo.png", "green": "up"})"),
         "/normal_map/green: unknown key (known: file, convention)"},
        // Nesting is refused before the tree is built (100000 levels overflowed the stack).
        {"nested_too_deep", v1(R"("description": )" + std::string(100000, '[') + std::string(100000, ']')),
         "/description/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0: nested more than 32 levels deep"},
        {"nested_objects_too_deep", [] {
             std::string t = R"({"plab_preset": 1, "x": )";
             for (int i = 0; i < 5000; ++i) t += R"({"a": )";
             return t + "0" + std::string(5000, '}') + "}";
         }(), ": nested more than 32 levels deep"},
    };

    // Generator parameters, from the generator's own table (so the case follows its ranges).
    const GeneratorInfo* bricks = findGenerator("bricks");
    EXPECT_NE(bricks, nullptr);
    if (bricks) {
        for (const GeneratorParamInfo& p : bricks->params) {
            const std::string key = p.key;
            const std::string over = nlohmann::json(p.max + 1.0).dump();
            cases.push_back({"bricks_" + key + "_over",
                             v1(R"("height_map": {"generator": "bricks", ")" + key + "\": " + over + "}"),
                             "/height_map/" + key + ": " + over + " is outside ["});
            if (p.integer)
                cases.push_back({"bricks_" + key + "_fraction",
                                 v1(R"("height_map": {"generator": "bricks", ")" + key + "\": 1.25}"),
                                 "/height_map/" + key + ": expected an integer, got 1.25"});
        }
    }
    return cases;
}

namespace {

class BadPreset : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadPreset, IsRefusedWithOneLineNamingFileAndPath) {
    const fs::path dir = testDir();
    writeFile(dir / "relief.png", "not decoded here");
    writeFile(dir / "albedo.png", "not decoded here");
    const std::string file = (dir / "bad.json").string();
    std::string expected = GetParam().expected;
    if (const size_t at = expected.find("@DIR@"); at != std::string::npos)
        expected.replace(at, 5, dir.lexically_normal().string());

    const std::string message = errorOf([&] { parsePreset(GetParam().json, file); });
    EXPECT_NE(message.find(expected), std::string::npos)
        << "message: " << message << "\nexpected: " << expected;
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;

    // loadPreset gives the same message for the same text on disk.
    writeFile(file, GetParam().json);
    EXPECT_EQ(errorOf([&] { loadPreset(file); }), message);
}

INSTANTIATE_TEST_SUITE_P(Table, BadPreset, ::testing::ValuesIn(badCases()),
                         [](const ::testing::TestParamInfo<BadCase>& c) { return c.param.name; });

TEST(BadPresetTable, IsLargeAndNamesAreUnique) {
    const auto cases = badCases();
    EXPECT_GE(cases.size(), 25u);
    std::set<std::string> names;
    for (const auto& c : cases) EXPECT_TRUE(names.insert(c.name).second) << c.name;
}

// ----------------------------------------------------------------------------------------------
// Good presets: defaults, every key, round trips.
// ----------------------------------------------------------------------------------------------

TEST(PresetParse, VersionOnlyGivesEveryDefault) {
    const fs::path dir = testDir();
    const std::string file = (dir / "p.json").string();
    const Preset p = parsePreset(R"({"plab_preset": 1})", file);
    Preset expected;
    expected.path = file;
    expected.heightMap.generator.params = defaultParams(expected.heightMap.generator.name);
    expectSamePreset(p, expected);
    EXPECT_TRUE(p.light.has_value());
    EXPECT_FALSE(p.check.has_value());
    EXPECT_FALSE(p.heightMap.file.has_value());
}

TEST(PresetParse, SmallestPresetFromDesign) {
    const fs::path dir = testDir();
    writeFile(dir / "relief.png", "x");
    const std::string file = (dir / "small.json").string();
    const Preset p = parsePreset(R"({"plab_preset": 1,
 "technique": {"name": "pom", "height_scale": 0.08, "reference_plane": 1.0},
 "height_map": {"file": "relief.png"},
 "wrap": "repeat"})",
                                 file);
    Preset expected;
    expected.path = file;
    expected.technique.kind = TechniqueKind::Pom;
    expected.technique.heightScale = 0.08f;
    expected.technique.referencePlane = 1.0f;
    expected.heightMap.file = (dir / "relief.png").string();
    expected.wrap = Wrap::Repeat;
    expectSamePreset(p, expected);
    EXPECT_EQ(p.effects, std::vector<std::string>{"lighting"});
}

// Every key set to something other than its default.
const char* kEveryKey = R"json({
  "plab_preset": 1,
  "description": "every key, \"quoted\" and\nmulti-line",
  "technique": {"name": "relief", "height_scale": 0.125, "reference_plane": 0.3, "min_steps": 4,
                "max_steps": 64.0, "refine_steps": 9},
  "height_map": {"file": "maps/relief.png", "channel": "a", "normalize": true},
  "albedo": {"file": "maps/albedo.png"},
  "normal_map": {"file": "maps/albedo.png", "convention": "directx"},
  "wrap": "clamp",
  "effects": ["self_shadow", "lighting", "debug_uv", "silhouette_clip", "depth_offset", "lod_fade"],
  "light": {"direction": [-0.3, 0.1, 2], "color": [1, 0.9, 0.7], "intensity": 2.5, "ambient": 0.05},
  "mesh": {"kind": "sphere", "uv_scale": [2, 3.5], "uv_offset": 1000.25, "segments": 96},
  "camera": {"azimuth_deg": -120, "elevation_deg": 12.5, "distance": 4.1, "target": [0.1, -0.2, 0.3],
             "projection": "orthographic", "fov_deg": 30, "ortho_height": 2.2},
  "render": {"size": [640, 360], "background": [0, 0.5, 1]},
  "check": {"reference": "refs/every.png", "renderer": "llvmpipe (LLVM 15.0.6, 256 bits)",
            "fail_threshold": 0.05, "max_fail_fraction": 0.01, "max_error": 0.5}
})json";

TEST(PresetParse, EveryKeyIsRead) {
    const fs::path dir = testDir();
    writeFile(dir / "maps/relief.png", "x");
    writeFile(dir / "maps/albedo.png", "x");
    const Preset p = parsePreset(kEveryKey, (dir / "every.json").string());
    EXPECT_EQ(p.description, "every key, \"quoted\" and\nmulti-line");
    EXPECT_EQ(p.technique.kind, TechniqueKind::Relief);
    EXPECT_EQ(p.technique.heightScale, 0.125f);
    EXPECT_EQ(p.technique.referencePlane, 0.3f);
    EXPECT_EQ(p.technique.minSteps, 4);
    EXPECT_EQ(p.technique.maxSteps, 64);
    EXPECT_EQ(p.technique.refineSteps, 9);
    EXPECT_EQ(p.heightMap.file, (dir / "maps/relief.png").string());
    EXPECT_EQ(p.heightMap.channel, 3);
    EXPECT_TRUE(p.heightMap.normalize);
    EXPECT_EQ(p.albedo.file, (dir / "maps/albedo.png").string());
    ASSERT_TRUE(p.normalMap);
    EXPECT_EQ(p.normalMap->file, (dir / "maps/albedo.png").string());
    EXPECT_EQ(p.normalMap->convention, NormalConvention::DirectX);
    EXPECT_EQ(p.wrap, Wrap::Clamp);
    EXPECT_EQ(p.effects.size(), 6u);
    EXPECT_EQ(p.effects.front(), "self_shadow");
    ASSERT_TRUE(p.light);
    EXPECT_EQ(p.light->direction, glm::vec3(-0.3f, 0.1f, 2.0f));
    EXPECT_EQ(p.light->intensity, 2.5f);
    EXPECT_EQ(p.mesh.kind, MeshKind::Sphere);
    EXPECT_EQ(p.mesh.uvScale, glm::vec2(2.0f, 3.5f));
    EXPECT_EQ(p.mesh.uvOffset, glm::vec2(1000.25f));
    EXPECT_EQ(p.mesh.segments, 96);
    EXPECT_EQ(p.camera.azimuthDeg, -120.0f);
    EXPECT_EQ(p.camera.projection, Projection::Orthographic);
    EXPECT_EQ(p.camera.target, glm::vec3(0.1f, -0.2f, 0.3f));
    EXPECT_EQ(p.renderSize, glm::ivec2(640, 360));
    EXPECT_EQ(p.background, glm::vec3(0.0f, 0.5f, 1.0f));
    ASSERT_TRUE(p.check);
    EXPECT_EQ(p.check->reference, (dir / "refs/every.png").string());  // need not exist
    EXPECT_FALSE(fs::exists(p.check->reference));
    EXPECT_EQ(p.check->renderer, "llvmpipe (LLVM 15.0.6, 256 bits)");
    EXPECT_EQ(p.check->maxFailFraction, 0.01);
}

// Presets written before the volume took the map's resolution give distance_volume_size: its height
// count is read as distance_layers (u, v are checked, then unused), and the writer spells it anew.
TEST(PresetParse, OlderDistanceVolumeSizeGivesTheLayers) {
    const std::string file = (testDir() / "old.json").string();
    const Preset a = parsePreset(R"({"plab_preset": 1, "technique": {"name": "distance", "distance_volume_size": [64, 64, 24]}})", file);
    EXPECT_EQ(a.technique.distanceLayers, 24);
    const Preset b = parsePreset(R"({"plab_preset": 1, "technique": {"distance_volume_size": 8}})", file);
    EXPECT_EQ(b.technique.distanceLayers, 8);
    const std::string text = presetToJson(a, file);
    EXPECT_NE(text.find("\"distance_layers\": 24"), std::string::npos) << text;
    EXPECT_EQ(text.find("distance_volume_size"), std::string::npos) << text;
}

TEST(PresetParse, NullLightAndCheckAndGeneratorForms) {
    const fs::path dir = testDir();
    const Preset p = parsePreset(R"({"plab_preset": 1, "light": null, "check": null, "effects": [],
        "height_map": {"generator": "bricks", "size": [128, 64], "mortar": 0.1},
        "albedo": {"generator": "constant", "color": [0.2, 0.4, 0.6]}})",
                                 (dir / "p.json").string());
    EXPECT_FALSE(p.light);
    EXPECT_FALSE(p.check);
    EXPECT_TRUE(p.effects.empty());
    EXPECT_EQ(p.heightMap.generator.name, "bricks");
    EXPECT_EQ(p.heightMap.generator.width, 128);
    EXPECT_EQ(p.heightMap.generator.height, 64);
    auto params = defaultParams("bricks");
    params["mortar"] = 0.1;
    EXPECT_EQ(p.heightMap.generator.params, params);
    EXPECT_EQ(p.albedo.generator, "constant");
    EXPECT_EQ(p.albedo.color, glm::vec3(0.2f, 0.4f, 0.6f));
}

// parse(toJson(p)) == p, and toJson is stable (the second write gives the same text).
struct RoundTripCase {
    const char* name;
    const char* json;
};
const RoundTripCase kRoundTrips[] = {
    {"version_only", R"({"plab_preset": 1})"},
    {"every_key", kEveryKey},
    {"generator_no_light", R"({"plab_preset": 1, "light": null, "effects": ["debug_steps"],
        "height_map": {"generator": "noise", "size": 33, "octaves": 3, "gain": 0.7},
        "albedo": {"generator": "constant", "color": [0.1, 0.2, 0.3]}, "mesh": {"uv_scale": 0.001}})"},
    {"awkward_floats", R"({"plab_preset": 1, "technique": {"height_scale": 0.1, "reference_plane": 0.7},
        "camera": {"distance": 0.05, "ortho_height": 0.001, "fov_deg": 33.3333},
        "check": {"reference": "../elsewhere/ref.png", "fail_threshold": 0.1}})"},
};

class PresetRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(PresetRoundTrip, ParseOfToJsonIsTheSame) {
    const fs::path dir = testDir();
    writeFile(dir / "maps/relief.png", "x");
    writeFile(dir / "maps/albedo.png", "x");
    const std::string file = (dir / "p.json").string();
    const Preset p = parsePreset(GetParam().json, file);
    const std::string text = presetToJson(p, file);
    const Preset q = parsePreset(text, file);
    expectSamePreset(q, p);
    EXPECT_EQ(presetToJson(q, file), text);
}

INSTANTIATE_TEST_SUITE_P(Cases, PresetRoundTrip, ::testing::ValuesIn(kRoundTrips),
                         [](const ::testing::TestParamInfo<RoundTripCase>& c) {
                             return std::string(c.param.name);
                         });

TEST(PresetToJson, FloatsSetInCodeRoundTripExactlyAndReadShort) {
    const fs::path dir = testDir();
    Preset p;
    p.path = (dir / "p.json").string();
    p.technique.heightScale = 0.08f;
    p.camera.fovDeg = 1.0f / 3.0f * 100.0f;
    p.light->direction = glm::vec3(0.1f, 0.2f, 0.3f);
    p.heightMap.generator.params = defaultParams(p.heightMap.generator.name);
    const std::string text = presetToJson(p, p.path);
    EXPECT_NE(text.find("\"height_scale\": 0.08,"), std::string::npos) << text;
    expectSamePreset(parsePreset(text, p.path), p);
}

TEST(PresetToJson, WritesEveryKeyInAStableOrder) {
    const fs::path dir = testDir();
    Preset p;
    p.check = CheckBlock{};
    p.check->reference = (dir / "ref.png").string();
    const std::string text = presetToJson(p, (dir / "p.json").string());
    const auto j = nlohmann::ordered_json::parse(text);
    std::vector<std::string> keys;
    for (const auto& item : j.items()) keys.push_back(item.key());
    EXPECT_EQ(keys,
              (std::vector<std::string>{"plab_preset", "description", "technique", "height_map", "albedo",
                                        "normal_map", "wrap", "effects", "light", "mesh", "camera", "render", "check"}));
    EXPECT_EQ(j["plab_preset"], 1);
    EXPECT_EQ(j["technique"].size(), 6u);
    EXPECT_EQ(j["light"].size(), 4u);
    EXPECT_EQ(j["mesh"].size(), 4u);
    EXPECT_EQ(j["camera"].size(), 7u);
    EXPECT_EQ(j["render"].size(), 2u);
    EXPECT_EQ(j["check"].size(), 5u);
    EXPECT_EQ(j["check"]["reference"], "ref.png");
    EXPECT_TRUE(j["normal_map"].is_null());
    // Every generator parameter, defaults included, and invert.
    EXPECT_EQ(j["height_map"].size(), 3u + findGenerator(p.heightMap.generator.name)->params.size());  // + generator, size, invert
    // Arrays of numbers stay on one line.
    EXPECT_NE(text.find("\"size\": [384, 384]"), std::string::npos) << text;
}

// The presets shipped in presets/ load, and survive a save to another directory unchanged.
TEST(ShippedPresets, LoadAndRoundTrip) {
    const fs::path dir = testDir();
    size_t count = 0;
    for (const auto& e : fs::directory_iterator(fs::path(PLAB_SOURCE_DIR) / "presets")) {
        if (e.path().extension() != ".json") continue;
        ++count;
        SCOPED_TRACE(e.path().string());
        const Preset p = loadPreset(e.path().string());
        const fs::path copy = dir / "copies" / e.path().filename();
        fs::create_directories(copy.parent_path());
        savePreset(p, copy.string());
        Preset q = loadPreset(copy.string());
        q.path = p.path;
        expectSamePreset(q, p);
    }
    EXPECT_GT(count, 0u) << "presets/default.json at least";
}

// ----------------------------------------------------------------------------------------------
// Paths: resolved against the preset's directory on read, made relative to the target on write.
// ----------------------------------------------------------------------------------------------

TEST(PresetPaths, RelativeToThePresetsDirectory) {
    const fs::path dir = testDir();
    writeFile(dir / "maps/relief.png", "x");
    const std::string file = (dir / "sub/p.json").string();
    const Preset p = parsePreset(R"({"plab_preset": 1, "height_map": {"file": "../maps/./relief.png"},
                                     "check": {"reference": "refs/p.png"}})",
                                 file);
    EXPECT_EQ(*p.heightMap.file, (dir / "maps/relief.png").string());
    EXPECT_EQ(p.check->reference, (dir / "sub/refs/p.png").string());

    // Written beside the original: the same relative names.
    auto j = nlohmann::json::parse(presetToJson(p, file));
    EXPECT_EQ(j["height_map"]["file"], "../maps/relief.png");
    EXPECT_EQ(j["check"]["reference"], "refs/p.png");
    // Written elsewhere: relative to the new directory, and they still name the same files.
    const std::string moved = (dir / "maps/deeper/q.json").string();
    j = nlohmann::json::parse(presetToJson(p, moved));
    EXPECT_EQ(j["height_map"]["file"], "../relief.png");
    EXPECT_EQ(j["check"]["reference"], "../../sub/refs/p.png");
    const Preset q = parsePreset(presetToJson(p, moved), moved);
    EXPECT_EQ(q.heightMap.file, p.heightMap.file);
    EXPECT_EQ(q.check->reference, p.check->reference);
}

TEST(PresetPaths, AbsoluteNamesAreWrittenRelativeUnlessOnlyTheRootIsShared) {
    const fs::path dir = testDir();
    writeFile(dir / "outside/relief.png", "x");
    const std::string abs = fs::absolute(dir / "outside/relief.png").lexically_normal().string();
    const std::string file = (dir / "presets/p.json").string();
    Preset p = parsePreset(R"({"plab_preset": 1, "height_map": {"file": ")" + abs + "\"}}", file);
    EXPECT_EQ(*p.heightMap.file, abs);
    auto j = nlohmann::json::parse(presetToJson(p, file));
    EXPECT_EQ(j["height_map"]["file"], "../outside/relief.png");

    // /dev/null shares only "/" with the test directory: a chain of ".." would be fragile.
    p = parsePreset(R"({"plab_preset": 1, "height_map": {"file": "/dev/null"}})", file);
    EXPECT_EQ(*p.heightMap.file, "/dev/null");
    j = nlohmann::json::parse(presetToJson(p, file));
    EXPECT_EQ(j["height_map"]["file"], "/dev/null");
}

TEST(PresetLoad, ReadsTheFileAndNamesItInErrors) {
    const fs::path dir = testDir();
    writeFile(dir / "relief.png", "x");
    const std::string file = (dir / "p.json").string();
    writeFile(file, R"({"plab_preset": 1, "height_map": {"file": "relief.png"}, "wrap": "clamp"})");
    const Preset p = loadPreset(file);
    EXPECT_EQ(p.path, file);
    EXPECT_EQ(p.wrap, Wrap::Clamp);
    EXPECT_EQ(*p.heightMap.file, (dir / "relief.png").string());

    const std::string missing = (dir / "missing.json").string();
    EXPECT_EQ(errorOf([&] { loadPreset(missing); }), missing + ": cannot read: No such file or directory");
    EXPECT_EQ(errorOf([&] { loadPreset(dir.string()); }), dir.string() + ": cannot read: Is a directory");
}

TEST(PresetLoad, RefusesAFileOverTheSizeLimitBeforeReadingIt) {
    const fs::path file = testDir() / "huge.json";
    const std::string text = R"({"plab_preset": 1, "description": ")" + std::string(kMaxPresetBytes, 'x') + "\"}";
    writeFile(file, text);
    EXPECT_EQ(errorOf([&] { loadPreset(file.string()); }),
              file.string() + ": " + std::to_string(text.size()) + " bytes; a preset may be at most " +
                  std::to_string(kMaxPresetBytes) + " bytes");
}

TEST(PresetLoad, EmptyFileIsASyntaxErrorAtLine1) {
    const fs::path dir = testDir();
    const std::string file = (dir / "empty.json").string();
    writeFile(file, "");
    const std::string message = errorOf([&] { loadPreset(file); });
    EXPECT_EQ(message.rfind(file + ": line 1, column 1: JSON syntax error", 0), 0u) << message;
}

// ----------------------------------------------------------------------------------------------
// Atomic save: temporary file + rename; a failure leaves the old file and no temporary behind.
// ----------------------------------------------------------------------------------------------

TEST(PresetSave, CreatesAndReplacesThroughRename) {
    const fs::path dir = testDir();
    const fs::path target = dir / "p.json";
    Preset p;
    p.description = "first";
    savePreset(p, target.string());
    EXPECT_EQ(loadPreset(target.string()).description, "first");
    EXPECT_EQ(entries(dir), std::set<std::string>{"p.json"});

    // A hard link to the old file keeps the old text: the save wrote a new file and renamed it
    // over, rather than truncating and rewriting the old one in place.
    const std::string oldText = readFile(target);
    fs::create_hard_link(target, dir / "old-link.json");
    p.description = "second";
    savePreset(p, target.string());
    EXPECT_EQ(loadPreset(target.string()).description, "second");
    EXPECT_EQ(readFile(dir / "old-link.json"), oldText);
    EXPECT_EQ(readFile(target), presetToJson(p, target.string()));
    EXPECT_EQ(entries(dir), (std::set<std::string>{"old-link.json", "p.json"}));
}

TEST(PresetSave, KeepsTheOldFilesPermissions) {
    const fs::path dir = testDir();
    const fs::path target = dir / "p.json";
    writeFile(target, "old");
    fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    savePreset(Preset{}, target.string());
    EXPECT_EQ(fs::status(target).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(PresetSave, IntoAMissingDirectoryThrowsAndCreatesNothing) {
    const fs::path dir = testDir();
    const fs::path target = dir / "no/such/dir/p.json";
    const std::string message = errorOf([&] { savePreset(Preset{}, target.string()); });
    EXPECT_EQ(message.rfind(target.string() + ": cannot write: ", 0), 0u) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(dir / "no"));
    EXPECT_TRUE(entries(dir).empty());
}

TEST(PresetSave, UnderAFileThrows) {
    const fs::path dir = testDir();
    writeFile(dir / "plain", "a file, not a directory");
    const std::string message = errorOf([&] { savePreset(Preset{}, (dir / "plain/p.json").string()); });
    EXPECT_NE(message.find("cannot write"), std::string::npos) << message;
    EXPECT_EQ(readFile(dir / "plain"), "a file, not a directory");
    EXPECT_EQ(entries(dir), std::set<std::string>{"plain"});
}

TEST(PresetSave, FailedRenameRemovesTheTemporary) {
    // The target is a non-empty directory: the temporary is written, the rename fails (as root too).
    const fs::path dir = testDir();
    writeFile(dir / "p.json/inside", "keep");
    const std::string message = errorOf([&] { savePreset(Preset{}, (dir / "p.json").string()); });
    EXPECT_NE(message.find("cannot write: cannot replace the file: Is a directory"), std::string::npos) << message;
    EXPECT_EQ(entries(dir), std::set<std::string>{"p.json"});
    EXPECT_EQ(readFile(dir / "p.json/inside"), "keep");
}

TEST(PresetSave, IntoAReadOnlyDirectoryLeavesTheOldFile) {
    if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
    const fs::path dir = testDir();
    const fs::path target = dir / "p.json";
    writeFile(target, "old");
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string message = errorOf([&] { savePreset(Preset{}, target.string()); });
    fs::permissions(dir, fs::perms::owner_all);
    EXPECT_NE(message.find("Permission denied"), std::string::npos) << message;
    EXPECT_EQ(readFile(target), "old");
    EXPECT_EQ(entries(dir), std::set<std::string>{"p.json"});
}

TEST(PresetSave, RefusesAPresetThatWouldNotLoadAndKeepsTheOldFile) {
    const fs::path dir = testDir();
    const fs::path target = dir / "p.json";
    writeFile(target, "old");
    Preset p;
    p.technique.heightScale = std::numeric_limits<float>::quiet_NaN();
    std::string message = errorOf([&] { savePreset(p, target.string()); });
    EXPECT_EQ(message,
              target.string() +
                  ": not saved, the preset is invalid: /technique/height_scale: expected a number, got null");
    p = Preset{};
    p.heightMap.generator.params["no_such_param"] = 1.0;
    message = errorOf([&] { savePreset(p, target.string()); });
    EXPECT_NE(message.find("/height_map/no_such_param: unknown key"), std::string::npos) << message;
    EXPECT_EQ(readFile(target), "old");
    EXPECT_EQ(entries(dir), std::set<std::string>{"p.json"});
}

TEST(PresetSave, ThroughASymlinkKeepsTheLink) {
    const fs::path dir = testDir();
    writeFile(dir / "real.json", "old");
    fs::create_symlink("real.json", dir / "link.json");
    Preset p;
    p.description = "via link";
    savePreset(p, (dir / "link.json").string());
    EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
    EXPECT_EQ(loadPreset((dir / "real.json").string()).description, "via link");
}

}  // namespace
}  // namespace plab
