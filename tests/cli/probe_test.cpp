// `plab probe`: the stable JSON keys, agreement with the GPU at a rendered pixel, and null exact
// answers where B is undefined.
#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include <nlohmann/json.hpp>

namespace {

using Output = plab::test::CommandOutput;

Output plab(const std::string& args) { return plab::test::runPlab(args); }

std::string preset(const char* name) { return std::string(PLAB_SOURCE_DIR) + "/presets/" + name + ".json"; }

TEST(Probe, UvEyeHasTheStableKeysForEveryTechnique) {
    const Output r = plab("probe " + preset("default") + " --uv 0.3,0.4 --eye 0.5,0.2,0.3");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["plab_probe"], 1);
    ASSERT_TRUE(j["exact"].is_object());
    EXPECT_EQ(j["exact"]["uv"].size(), 2u);
    EXPECT_TRUE(j["exact"]["z"].is_number());
    EXPECT_EQ(j["techniques"].size(), 10u);
    for (const char* t : {"flat", "parallax", "offset_limited", "steep", "pom", "relief", "secant", "cone", "distance",
                          "maxmip"}) {
        ASSERT_TRUE(j["techniques"].contains(t)) << t;
        const auto& tj = j["techniques"][t];
        EXPECT_EQ(tj["uv"].size(), 2u);
        EXPECT_TRUE(tj["error_texels"].is_number()) << t;
        EXPECT_TRUE(tj["signed_error_texels"].is_number()) << t;
        EXPECT_EQ(tj["samples"].size(), tj["steps"].get<size_t>()) << t << ": one sample per step";
        EXPECT_GE(tj["fetches"].get<int>(), tj["steps"].get<int>()) << t << ": every step reads at least once";
        EXPECT_GE(tj["iterations"].get<int>(), 0) << t;
        for (const auto& s : tj["samples"]) EXPECT_EQ(s.size(), 3u);
    }
    EXPECT_EQ(j["techniques"]["flat"]["steps"], 0);
}

TEST(Probe, PixelAgreesWithTheGpu) {
    for (const char* p : {"default", "relief_pyramids_sphere", "pom_grazing_noise"}) {
        const Output r = plab("probe " + preset(p) + " --pixel 160,165");
        ASSERT_EQ(r.status, 0) << p << ": " << r.out;
        const auto j = nlohmann::json::parse(r.out);
        const std::string technique = j["gpu"]["technique"];
        const auto& cpu = j["techniques"][technique];
        // The probe runs the CPU twin on the GPU's own To and E (twin tolerance 1e-3 texels on a
        // 256^2 map = 4e-6 uv).
        EXPECT_NEAR(cpu["uv"][0].get<double>(), j["gpu"]["uv"][0].get<double>(), 4e-6) << p;
        EXPECT_NEAR(cpu["uv"][1].get<double>(), j["gpu"]["uv"][1].get<double>(), 4e-6) << p;
        EXPECT_EQ(cpu["steps"], j["gpu"]["steps"]) << p;
    }
}

TEST(Probe, BackFacingEyeHasNoExactHitAndTechniquesReturnTo) {
    const Output r = plab("probe " + preset("default") + " --uv 0.25,0.75 --eye 0.3,0.1,-0.5");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["exact"].is_null());
    for (const auto& [name, t] : j["techniques"].items()) {
        EXPECT_TRUE(t["error_texels"].is_null()) << name;
        EXPECT_FLOAT_EQ(t["uv"][0].get<float>(), 0.25f) << name;
        EXPECT_FLOAT_EQ(t["uv"][1].get<float>(), 0.75f) << name;
    }
}

TEST(Probe, BadArgumentsExitTwo) {
    for (const std::string& args : {"probe " + preset("default"), "probe " + preset("default") + " --uv 1,2",
                                   "probe " + preset("default") + " --pixel 9999,0",
                                   "probe " + preset("default") + " --uv 1,x --eye 0,0,1",
                                   "probe " + preset("default") + " --pixel 0,0 --technique nope"}) {
        const Output r = plab(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    }
}

}  // namespace
