// platform/frame_trial.h against the real plab binary: a good shader passes; an endless loop (a
// copy of the shaders) times out at the child's limit and leaves no process behind (reaped: kill(pid,
// 0) says ESRCH, so no zombie either); a compile error fails with the compiler's file:line; a newer
// trial kills the one it supersedes; destroying a trial kills its child and removes its directory.
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "io/preset_io.h"
#include "platform/frame_trial.h"
#include "shader_copies.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::FrameTrial;
using plab::FrameTrialRequest;

bool processGone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

// `limit`: the trial's frame limit, which covers the 160x90 frame only (the child builds its program
// before arming it, Renderer::warmUp; its start-up has startupAllowanceSeconds of its own).
FrameTrialRequest requestFor(FrameTrial& trial, const fs::path& shaders, double limit = 2.0) {
    // The default preset as the editor writes it: paths relative to the trial's own directory.
    const plab::Preset preset = plab::loadPreset(plab::test::presetPath("default.json"));
    std::ofstream(trial.presetPath()) << plab::presetToJson(preset, trial.presetPath());
    FrameTrialRequest r;
    r.presetFile = trial.presetPath();
    r.shaderDir = shaders.string();
    r.width = 160;
    r.height = 90;
    r.timeLimitSeconds = limit;
    r.startupAllowanceSeconds = 60.0;
    r.executable = PLAB_EXE;
    return r;
}

// Polls as the editor does, once a frame, until the trial ends (bounded: a test never hangs).
FrameTrial::State waitForEnd(FrameTrial& trial) {
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (trial.poll() == FrameTrial::State::Running && std::chrono::steady_clock::now() < giveUp)
        std::this_thread::sleep_for(std::chrono::milliseconds(16));
    return trial.state();
}

TEST(FrameTrial, AGoodShaderPasses) {
    const fs::path shaders = plab::test::copyShaders(plab::test::scratchDir("cli", "trial_good") / "shaders");
    FrameTrial trial;
    trial.start(requestFor(trial, shaders));
    EXPECT_EQ(trial.state(), FrameTrial::State::Running);
    EXPECT_EQ(waitForEnd(trial), FrameTrial::State::Passed) << trial.message();
    EXPECT_TRUE(processGone(trial.pid()));
}

TEST(FrameTrial, AnEndlessLoopTimesOutAtTheLimitAndLeavesNoProcess) {
    const fs::path shaders = plab::test::copyShadersWithEndlessMarch(plab::test::scratchDir("cli", "trial_endless") / "shaders");
    FrameTrial trial;
    trial.start(requestFor(trial, shaders, 1.5));
    const pid_t pid = trial.pid();
    ASSERT_GT(pid, 0);
    EXPECT_EQ(waitForEnd(trial), FrameTrial::State::TimedOut) << trial.message();
    EXPECT_NE(trial.message().find("the frame did not finish within 1.5 s"), std::string::npos) << trial.message();
    EXPECT_EQ(trial.message().find('\n'), std::string::npos) << "one line: " << trial.message();
    EXPECT_TRUE(processGone(pid));
}

TEST(FrameTrial, ACompileErrorFailsWithTheCompilersFileAndLine) {
    const fs::path shaders = plab::test::copyShaders(plab::test::scratchDir("cli", "trial_broken") / "shaders");
    const fs::path frag = shaders / "parallax.frag";
    std::string text = plab::test::readFileText(frag);
    const size_t main = text.find("void main() {");
    ASSERT_NE(main, std::string::npos);
    const int line = int(std::count(text.begin(), text.begin() + ptrdiff_t(main), '\n')) + 2;
    text.insert(text.find('\n', main) + 1, "    this is not glsl;\n");
    std::ofstream(frag, std::ios::binary) << text;
    FrameTrial trial;
    trial.start(requestFor(trial, shaders));
    EXPECT_EQ(waitForEnd(trial), FrameTrial::State::Failed) << trial.message();
    EXPECT_NE(trial.message().find("parallax.frag:" + std::to_string(line) + ": error"), std::string::npos)
        << trial.message();
}

TEST(FrameTrial, ANewerTrialKillsTheOneItSupersedes) {
    const fs::path dir = plab::test::scratchDir("cli", "trial_superseded");
    const fs::path endless = plab::test::copyShadersWithEndlessMarch(dir / "endless");
    const fs::path good = plab::test::copyShaders(dir / "good");
    FrameTrial trial;
    trial.start(requestFor(trial, endless, 60.0));
    const pid_t first = trial.pid();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(trial.poll(), FrameTrial::State::Running);
    trial.start(requestFor(trial, good));
    EXPECT_TRUE(processGone(first));
    EXPECT_NE(trial.pid(), first);
    EXPECT_EQ(waitForEnd(trial), FrameTrial::State::Passed) << trial.message();
}

TEST(FrameTrial, DestroyingATrialKillsItsChildAndRemovesItsDirectory) {
    const fs::path endless = plab::test::copyShadersWithEndlessMarch(plab::test::scratchDir("cli", "trial_dropped") / "shaders");
    pid_t pid = 0;
    fs::path dir;
    {
        FrameTrial trial;
        trial.start(requestFor(trial, endless, 60.0));
        pid = trial.pid();
        dir = fs::path(trial.presetPath()).parent_path();
        EXPECT_TRUE(fs::is_directory(dir));
    }
    EXPECT_TRUE(processGone(pid));
    EXPECT_FALSE(fs::exists(dir));
}

TEST(FrameTrial, AMissingExecutableFailsAtOnce) {
    FrameTrial trial;
    FrameTrialRequest r = requestFor(trial, PLAB_SOURCE_DIR "/shaders");
    r.executable = "/nonexistent/plab";
    trial.start(r);
    EXPECT_EQ(trial.poll(), FrameTrial::State::Failed);
    EXPECT_NE(trial.message().find("/nonexistent/plab"), std::string::npos) << trial.message();
}

}  // namespace
