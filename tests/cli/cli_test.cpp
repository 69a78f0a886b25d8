// The plab binary end to end: every preset replays against its reference; a perturbed preset fails
// replay and leaves actual and diff images; bad input exits 2 with one line naming what is wrong.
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

using plab::test::CommandOutput;

CommandOutput run(const std::string& args) { return plab::test::runPlab(args); }

fs::path scratch(const std::string& name) { return plab::test::scratchDir("cli", name); }

std::string presetsDir() { return std::string(PLAB_SOURCE_DIR) + "/presets"; }

TEST(Cli, EveryPresetReplaysAgainstItsReference) {
    const CommandOutput r = run("replay --out " + scratch("replay-all").string());
    std::printf("%s", r.out.c_str());
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(r.out.find("FAIL"), std::string::npos);
}

TEST(Cli, PerturbedPresetFailsReplayAndLeavesDiffImages) {
    const fs::path dir = scratch("perturbed");
    // default.json with the height scale doubled, still checked against default.png.
    std::ifstream in(presetsDir() + "/default.json");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const std::string from = "\"height_scale\": 0.06", to = "\"height_scale\": 0.12";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), to);
    const std::string ref = "\"reference\": \"default.png\"";
    ASSERT_NE(text.find(ref), std::string::npos);
    text.replace(text.find(ref), ref.size(), "\"reference\": \"" + presetsDir() + "/default.png\"");
    std::ofstream(dir / "perturbed.json") << text;

    const CommandOutput r = run("replay " + (dir / "perturbed.json").string() + " --out " + (dir / "out").string());
    std::printf("%s", r.out.c_str());
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("FAIL"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "out" / "perturbed.actual.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "perturbed.diff.png"));
    EXPECT_NE(r.out.find((dir / "out" / "perturbed.diff.png").string()), std::string::npos) << "diff path printed";
}

// On the renderer that recorded default.png, replay allows one 8-bit step: each of these small
// changes of the technique (each would pass an eye test) fails it. With the preset's own
// tolerances (for another renderer) only the larger ones would.
TEST(Cli, ReplayOnTheRecordingRendererCatchesSmallTechniqueChanges) {
    std::ifstream in(presetsDir() + "/default.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string original = ss.str();
    const std::pair<std::string, std::string> changes[] = {
        {"\"max_steps\": 32", "\"max_steps\": 28"},
        {"\"min_steps\": 8", "\"min_steps\": 7"},
        {"\"height_scale\": 0.06", "\"height_scale\": 0.061"},
        {"\"name\": \"pom\"", "\"name\": \"secant\""},
    };
    const CommandOutput same = run("replay " + presetsDir() + "/default.json");
    ASSERT_EQ(same.status, 0) << same.out;
    if (same.out.find("the recording renderer") == std::string::npos)
        GTEST_SKIP() << "default.png was recorded on another renderer: " << same.out;
    int k = 0;
    for (const auto& [from, to] : changes) {
        const fs::path dir = scratch("small-change-" + std::to_string(k++));
        std::string text = original;
        ASSERT_NE(text.find(from), std::string::npos) << from;
        text.replace(text.find(from), from.size(), to);
        const std::string ref = "\"reference\": \"default.png\"";
        text.replace(text.find(ref), ref.size(), "\"reference\": \"" + presetsDir() + "/default.png\"");
        std::ofstream(dir / "changed.json") << text;
        const CommandOutput r = run("replay " + (dir / "changed.json").string() + " --out " + (dir / "out").string());
        EXPECT_EQ(r.status, 1) << to << ": " << r.out;
    }
}

TEST(Cli, RenderWritesThePng) {
    const fs::path out = scratch("render") / "default.png";
    const CommandOutput r = run("render " + presetsDir() + "/default.json -o " + out.string() + " --size 64x48");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_NE(r.out.find(out.string()), std::string::npos) << "prints where the picture went";
}

struct BadInput {
    const char* name;
    std::string args;
    std::string expected;  // substring of the one-line message
};

class CliBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneLine) {
    const CommandOutput r = run(GetParam().args);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find(GetParam().expected), std::string::npos) << r.out;
    std::string trimmed = r.out;
    while (!trimmed.empty() && trimmed.back() == '\n') trimmed.pop_back();
    EXPECT_EQ(trimmed.find('\n'), std::string::npos) << "one line: " << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    testing::Values(BadInput{"missing_preset", "render /nonexistent/x.json -o /tmp/x.png", "/nonexistent/x.json"},
                    BadInput{"render_without_output", "render " + presetsDir() + "/default.json", "--output"},
                    BadInput{"bad_size", "render " + presetsDir() + "/default.json -o /tmp/x.png --size 12by4",
                             "--size: 2 required WIDTHxHEIGHT missing"},
                    BadInput{"zero_size", "render " + presetsDir() + "/default.json -o /tmp/x.png --size 0x4",
                             "--size: Value 0 not in range 1 to 8192"},
                    BadInput{"unknown_command_option", "replay --frobnicate", "frobnicate"},
                    BadInput{"bad_shader_dir", "--shaders /nonexistent render " + presetsDir() +
                                                   "/default.json -o /tmp/x.png",
                             "/nonexistent"}),
    [](const testing::TestParamInfo<BadInput>& i) { return std::string(i.param.name); });

TEST(Cli, HelpListsTheCommands) {
    const CommandOutput r = run("--help");
    EXPECT_EQ(r.status, 0);
    for (const char* cmd : {"render", "replay", "edit"}) EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
    const CommandOutput sub = run("render --help");
    EXPECT_EQ(sub.status, 0);
    EXPECT_NE(sub.out.find("--size"), std::string::npos);
}

TEST(Cli, EditWithoutDisplaySaysSoAndFails) {
    const CommandOutput r =
        plab::test::runCommand("env -u DISPLAY " + std::string(PLAB_EXE) + " " + presetsDir() + "/default.json");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.out.find("no display"), std::string::npos) << r.out;
}

}  // namespace
