// --time-limit of render and replay: a frame that does not finish (a shader loop that never ends,
// in a copy of the shaders) stops the command with exit 3 and one line naming the preset and the
// limit, instead of hanging; with the real shaders the same limit changes nothing. `timeout` turns
// a hang into a failed test (status 124) rather than a stuck one.
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include "shader_copies.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;

using plab::test::CommandOutput;

CommandOutput guarded(const std::string& args) {
    return plab::test::runCommand("timeout 120 " + std::string(PLAB_EXE) + " " + args);
}

std::string trimmedOutput(std::string s) {
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
}

struct Stopped {
    const char* name;
    std::string command;  // after `--shaders DIR`; OUT is replaced by the scratch directory
};

class TimeLimit : public testing::TestWithParam<Stopped> {};

TEST_P(TimeLimit, AnEndlessShaderLoopStopsTheCommandWithOneLine) {
    const fs::path dir = plab::test::scratchDir("cli", std::string("time_limit_") + GetParam().name);
    const fs::path shaders = plab::test::copyShadersWithEndlessMarch(dir / "shaders");
    std::string command = GetParam().command;
    for (size_t at; (at = command.find("OUT")) != std::string::npos;) command.replace(at, 3, dir.string());
    const std::string preset = plab::test::presetPath("default.json");  // pom: the linear search runs

    const CommandOutput r = guarded("--shaders " + shaders.string() + " " + command + " --time-limit 2");
    EXPECT_EQ(r.status, 3) << r.out;
    const std::string expected =
        "plab: " + preset + ": the frame did not finish within 2 s (a shader loop that does not end?); stopped";
    EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
}

INSTANTIATE_TEST_SUITE_P(Commands, TimeLimit,
                         testing::Values(Stopped{"render", "render " + plab::test::presetPath("default.json") +
                                                               " -o OUT/out.png --size 96x64"},
                                         Stopped{"replay", "replay " + plab::test::presetPath("default.json") +
                                                               " --out OUT"}),
                         [](const testing::TestParamInfo<Stopped>& i) { return std::string(i.param.name); });

// The limit is the frame's alone: the program is built by Renderer::warmUp (an empty-scissor draw)
// before it is armed, so llvmpipe's compile, which a loaded machine can stretch past a second,
// is not in the 2 s; the 96x64 frame itself takes milliseconds.
TEST(TimeLimitRender, TheRealShadersRenderWithinTheLimit) {
    const fs::path out = plab::test::scratchDir("cli", "time_limit_ok") / "out.png";
    const CommandOutput r =
        guarded("render " + plab::test::presetPath("default.json") + " -o " + out.string() + " --size 96x64 --time-limit 2");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(fs::exists(out));
}

TEST(TimeLimitRender, ZeroMeansNoLimitAndANegativeLimitIsBadInput) {
    const fs::path out = plab::test::scratchDir("cli", "time_limit_zero") / "out.png";
    const std::string render = "render " + plab::test::presetPath("default.json") + " -o " + out.string() + " --size 32x32";
    EXPECT_EQ(guarded(render + " --time-limit 0").status, 0);
    const CommandOutput bad = guarded(render + " --time-limit -1");
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_NE(bad.out.find("--time-limit"), std::string::npos) << bad.out;
    EXPECT_EQ(trimmedOutput(bad.out).find('\n'), std::string::npos) << "one line: " << bad.out;
}

}  // namespace
