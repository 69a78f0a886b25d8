// `plab variants` end to end: what it prints for a preset that keeps everything it asks for and for
// one that drops effects (with the rule's reason), `--source`, bad input (exit 2, one line), and
// the golden check that a dropped effect does not change the replayed picture.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;

using Result = plab::test::CommandOutput;

Result plab(const std::string& args) { return plab::test::runPlab(args); }

std::string preset(const std::string& name) { return std::string(PLAB_SOURCE_DIR) + "/presets/" + name; }

fs::path scratch(const std::string& name) { return plab::test::scratchDir("cli-variants", name); }

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

size_t lineCount(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(CliVariants, KeptEffectsDefinesAndKey) {
    const Result r = plab("variants " + preset("effect_self_shadow.json"));
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("technique: pom\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("kept: lighting, self_shadow\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dropped: (none)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("#define PLAB_EFFECT_SELF_SHADOW 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("#define PLAB_EFFECT_DEPTH_OFFSET 0"), std::string::npos) << r.out;
    // technique 4 | lighting (bit 8) | self_shadow (bit 9)
    EXPECT_NE(r.out.find("key: 0x00304\n"), std::string::npos) << r.out;
}

TEST(CliVariants, DroppedEffectsSayWhy) {
    const Result r = plab("variants " + preset("effect_no_light.json"));
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("requested: lighting, self_shadow\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("kept: (none)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dropped: lighting: the scene has no light"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dropped: self_shadow: the scene has no light"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("#define PLAB_EFFECT_LIGHTING 0"), std::string::npos) << r.out;
}

// The shipped normal-map preset: lighting reads the normal map (key bit 17, PLAB_NORMAL_MAP 1).
TEST(CliVariants, ANormalMapIsPartOfTheVariant) {
    const Result r = plab("variants " + preset("normal_map_tiles.json"));
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("kept: lighting, self_shadow\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("textures/tiles_normal.png (opengl): read by lighting\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("#define PLAB_NORMAL_MAP 1\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("key: 0x20304\n"), std::string::npos) << r.out;
    const Result plain = plab("variants " + preset("effect_self_shadow.json"));
    EXPECT_NE(plain.out.find("normal_map: (none)"), std::string::npos) << plain.out;
    EXPECT_NE(plain.out.find("#define PLAB_NORMAL_MAP 0\n"), std::string::npos) << plain.out;
}

TEST(CliVariants, SourceIsTheExpandedFragmentShader) {
    const Result r = plab("variants " + preset("effect_depth_offset.json") + " --source");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(r.out.rfind("#version 450 core\n", 0), 0u) << r.out.substr(0, 200);
    EXPECT_NE(r.out.find("#define PLAB_DEPTH_LAYOUT depth_any\n"), std::string::npos);
    EXPECT_NE(r.out.find("layout(PLAB_DEPTH_LAYOUT) out float gl_FragDepth;"), std::string::npos);
    EXPECT_NE(r.out.find("#line 1 1\n"), std::string::npos) << "the #line table is kept";
    EXPECT_EQ(r.out.find("#include \""), std::string::npos) << "includes are expanded";
}

TEST(CliVariants, BadInputExitsTwoWithOneLine) {
    const fs::path dir = scratch("bad");
    std::ofstream(dir / "two_views.json") << R"({"plab_preset": 1, "effects": ["debug_steps", "debug_uv"]})";
    std::ofstream(dir / "unknown.json") << R"({"plab_preset": 1, "effects": ["lighting", "glow"]})";
    std::ofstream(dir / "error_view.json") << R"({"plab_preset": 1, "effects": ["debug_error"]})";
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        {"variants " + (dir / "two_views.json").string(), "/effects/1: \"debug_uv\": only one debug view per scene"},
        {"variants " + (dir / "unknown.json").string(), "/effects/1: unknown effect \"glow\""},
        {"variants " + (dir / "error_view.json").string(), "/effects/0: \"debug_error\" is not a GPU view"},
        {"variants " + (dir / "missing.json").string(), "missing.json"},
        {"variants", "preset"},
    };
    for (const Case& c : cases) {
        const Result r = plab(c.args);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
        EXPECT_EQ(lineCount(r.out), 1u) << r.out;
        EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    }
}

// Golden: the no-light preset with its dropped effects removed from the list replays against the
// very reference made with them listed (the comparison's tolerance is the preset's; the GL tier
// checks bit-identity in-process).
TEST(CliVariants, DroppingWhatCannotShowKeepsTheReplayedPicture) {
    const fs::path dir = scratch("golden");
    std::string text = readFile(preset("effect_no_light.json"));
    const std::string from = "\"effects\": [\"lighting\", \"self_shadow\"]";
    ASSERT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), "\"effects\": []");
    const std::string ref = "\"reference\": \"effect_no_light.png\"";
    ASSERT_NE(text.find(ref), std::string::npos);
    text.replace(text.find(ref), ref.size(), "\"reference\": \"" + preset("effect_no_light.png") + "\"");
    std::ofstream(dir / "no_effects.json") << text;
    const Result r = plab("replay " + (dir / "no_effects.json").string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 0) << r.out;
    // The same edit on a lit preset (lighting is kept there) does change the picture.
    std::string lit = readFile(preset("effect_self_shadow.json"));
    const std::string litFrom = "\"effects\": [\"lighting\", \"self_shadow\"]";
    ASSERT_NE(lit.find(litFrom), std::string::npos);
    lit.replace(lit.find(litFrom), litFrom.size(), "\"effects\": [\"lighting\"]");
    const std::string litRef = "\"reference\": \"effect_self_shadow.png\"";
    lit.replace(lit.find(litRef), litRef.size(), "\"reference\": \"" + preset("effect_self_shadow.png") + "\"");
    std::ofstream(dir / "no_shadow.json") << lit;
    const Result control = plab("replay " + (dir / "no_shadow.json").string() + " --out " + (dir / "out").string());
    EXPECT_EQ(control.status, 1) << control.out;
}

}  // namespace
