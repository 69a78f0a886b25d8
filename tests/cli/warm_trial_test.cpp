// platform/warm_trial.h against the real plab binary (`plab trial-server`): one child serves every
// request while frames pass (the spawn count stays 1: no process per save), each request's frames
// are answered in order, a frame that misses the limit ends that child (reaped: kill(pid, 0) says
// ESRCH) and the next request starts one more; a loop that runs only in part of the full frame
// passes the reduced frame and is caught by the full one; a compile error fails with the
// compiler's file:line; a superseded request's answers are not taken for the current one's.
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "io/preset_io.h"
#include "platform/warm_trial.h"
#include "shader_copies.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::WarmTrial;
using plab::WarmTrialRequest;
using State = WarmTrial::State;

bool processGone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

void writePreset(const WarmTrial& trial) {  // the default preset, as the editor writes the view
    const plab::Preset preset = plab::loadPreset(plab::test::presetPath("default.json"));
    std::ofstream(trial.presetPath()) << plab::presetToJson(preset, trial.presetPath());
}

WarmTrialRequest request(std::vector<std::pair<int, int>> sizes, double limit = 2.0) {
    WarmTrialRequest r;
    r.scene = 1;
    r.sizes = std::move(sizes);
    r.timeLimitSeconds = limit;
    return r;
}

// Polls as the editor does until the request ends (bounded: a test never hangs).
State waitForEnd(WarmTrial& trial) {
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (trial.poll() == State::Running && std::chrono::steady_clock::now() < giveUp)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return trial.state();
}

fs::path shadersFor(const char* name) {
    return plab::test::copyShaders(plab::test::scratchDir("cli", name) / "shaders");
}

TEST(WarmTrial, OneChildServesEverySaveWhileFramesPass) {
    const fs::path shaders = shadersFor("warm_good");
    WarmTrial trial(shaders.string(), PLAB_EXE);
    writePreset(trial);
    const fs::path march = shaders / "techniques" / "march.glsl";
    const std::string text = plab::test::readFileText(march);
    pid_t first = 0;
    for (int save = 0; save < 4; ++save) {
        std::ofstream(march, std::ios::binary) << text << "// save " << save << "\n";
        trial.start(request({{48, 27}, {160, 90}}));
        ASSERT_EQ(waitForEnd(trial), State::Passed) << "save " << save << ": " << trial.message();
        EXPECT_EQ(trial.passedFrames(), 2);
        if (save == 0) first = trial.pid();
        EXPECT_EQ(trial.pid(), first) << "save " << save << " was tried by another process";
    }
    EXPECT_EQ(trial.spawnCount(), 1);
    EXPECT_FALSE(processGone(first)) << "the warm child should still be there";
}

TEST(WarmTrial, AFrameThatMissesTheLimitEndsThatChildAndTheNextRequestStartsOne) {
    const fs::path shaders = shadersFor("warm_endless");
    const fs::path march = shaders / "techniques" / "march.glsl";
    const std::string text = plab::test::readFileText(march);
    WarmTrial trial(shaders.string(), PLAB_EXE);
    writePreset(trial);
    trial.start(request({{160, 90}}));
    ASSERT_EQ(waitForEnd(trial), State::Passed) << trial.message();
    const pid_t warm = trial.pid();

    std::ofstream(march, std::ios::binary) << plab::test::endlessMarch(text);
    trial.start(request({{160, 90}}, 1.0));
    EXPECT_EQ(waitForEnd(trial), State::TimedOut) << trial.message();
    EXPECT_NE(trial.message().find("the frame did not finish within 1 s"), std::string::npos) << trial.message();
    EXPECT_TRUE(processGone(warm)) << "the child that ran the endless frame is still there";

    std::ofstream(march, std::ios::binary) << text;
    trial.start(request({{160, 90}}));
    EXPECT_EQ(waitForEnd(trial), State::Passed) << trial.message();
    EXPECT_EQ(trial.spawnCount(), 2);
}

TEST(WarmTrial, ALoopInPartOfTheFullFramePassesTheReducedFrameAndIsCaughtByTheFullOne) {
    const fs::path shaders = shadersFor("warm_partial");
    const fs::path march = shaders / "techniques" / "march.glsl";
    const std::string partial = plab::test::endlessMarchRightOf(plab::test::readFileText(march), 100);
    std::ofstream(march, std::ios::binary) << partial;
    WarmTrial trial(shaders.string(), PLAB_EXE);
    writePreset(trial);
    trial.start(request({{64, 36}, {160, 90}}, 1.0));
    EXPECT_EQ(waitForEnd(trial), State::TimedOut) << trial.message();
    EXPECT_EQ(trial.passedFrames(), 1) << "the 64x36 frame lies left of x = 100 and finishes";
}

TEST(WarmTrial, ACompileErrorFailsWithTheCompilersFileAndLine) {
    const fs::path shaders = shadersFor("warm_broken");
    const fs::path march = shaders / "techniques" / "march.glsl";
    std::ofstream(march, std::ios::app) << "\nthis is not glsl;\n";
    WarmTrial trial(shaders.string(), PLAB_EXE);
    writePreset(trial);
    trial.start(request({{160, 90}}));
    EXPECT_EQ(waitForEnd(trial), State::Failed);
    EXPECT_NE(trial.message().find("march.glsl:"), std::string::npos) << trial.message();
    EXPECT_EQ(trial.signal(), 0);
}

TEST(WarmTrial, ASupersededRequestsAnswersAreNotTheCurrentOnes) {
    const fs::path shaders = shadersFor("warm_supersede");
    WarmTrial trial(shaders.string(), PLAB_EXE);
    writePreset(trial);
    trial.start(request({{160, 90}}));  // superseded before any answer is read
    trial.start(request({{48, 27}, {64, 36}, {160, 90}}));
    ASSERT_EQ(waitForEnd(trial), State::Passed) << trial.message();
    EXPECT_EQ(trial.passedFrames(), 3);
    EXPECT_EQ(trial.spawnCount(), 1);
}

}  // namespace
