// Headless through EGL (`--gl egl`, issue 25 item 5): on this machine Mesa's EGL drives llvmpipe, so
// every shipped preset must replay against its reference (recorded through OSMesa on llvmpipe)
// within replay's one 8-bit step; a render names the renderer; the bench records the backend and
// times by the wall clock on llvmpipe; an unknown backend is one line and exit 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::test::CommandOutput;

CommandOutput run(const std::string& args) { return plab::test::runPlab(args); }
fs::path scratch(const std::string& name) { return plab::test::scratchDir("cli", name); }
std::string presetsDir() { return std::string(PLAB_SOURCE_DIR) + "/presets"; }

TEST(Egl, EveryPresetReplaysThroughEglAsThroughOsmesa) {
    const fs::path dir = scratch("egl_replay");
    const CommandOutput r = run("--gl egl replay --out " + (dir / "out").string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("presets match their references"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("the recording renderer"), std::string::npos) << "the strict tolerance applies:\n" << r.out;
}

TEST(Egl, RenderAndBenchNameTheBackend) {
    const fs::path dir = scratch("egl_render");
    const CommandOutput r = run("--gl egl render " + presetsDir() + "/default.json -o " + (dir / "d.png").string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "d.png"));
    const fs::path json = dir / "bench.json";
    const CommandOutput b = run("--gl egl bench " + presetsDir() + "/bench/smooth.json --quick --frames 1 --techniques pom --json " +
                                json.string());
    ASSERT_EQ(b.status, 0) << b.out;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["machine"]["gl"], "egl");
    EXPECT_EQ(j["machine"]["timing"], nlohmann::json::array({"wall"})) << "llvmpipe: timer queries are not used";
}

TEST(Egl, AnUnknownBackendIsOneLineAndExit2) {
    const CommandOutput r = run("--gl vulkan render " + presetsDir() + "/default.json -o /dev/null");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("--gl"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

}  // namespace
