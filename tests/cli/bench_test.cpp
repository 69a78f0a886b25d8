// `plab bench --quick`: the JSON has every documented key and every run of the sweep, its per-pixel
// errors agree with `plab probe` at every sampled pixel, and the two ends are right: `flat` on a
// tilted plane is off by the analytic offset, and more steps never make POM's p99 worse on the
// smooth map (the bench's own figures, per elevation). Nothing about timing is asserted (tests
// assert behaviour; timing belongs to the bench itself).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "run_command.h"
#include "test_paths.h"
#include <nlohmann/json.hpp>

#include "core/exact_hit.h"
#include "core/image.h"
#include "core/probe.h"
#include "core/technique_table.h"
#include "io/scene_io.h"
#include "io/image_io.h"
#include "measure/measure.h"

namespace {
namespace fs = std::filesystem;

using Output = plab::test::CommandOutput;

Output plab(const std::string& args) { return plab::test::runPlab(args); }

fs::path outDir() {
    const fs::path d = fs::path(PLAB_TEST_OUTPUT_DIR) / "bench";
    fs::create_directories(d);
    return d;
}

// One quick run shared by the tests below (it takes a few seconds).
const nlohmann::json& quickRun() {
    static const nlohmann::json j = [] {
        const fs::path d = outDir();
        const Output r = plab("bench --quick " + std::string(PLAB_SOURCE_DIR) + "/presets/bench/smooth.json --json " +
                              (d / "quick.json").string() + " --plot " + (d / "quick.png").string() + " --markdown " +
                              (d / "quick.md").string());
        EXPECT_EQ(r.status, 0) << r.out;
        std::ifstream in(d / "quick.json");
        return nlohmann::json::parse(in);
    }();
    return j;
}

TEST(Bench, JsonHasEveryDocumentedKey) {
    const auto& j = quickRun();
    EXPECT_EQ(j["plab_bench"], 1);
    for (const char* k : {"renderer", "cpus", "timing", "resolution"}) EXPECT_TRUE(j["machine"].contains(k)) << k;
    ASSERT_FALSE(j["runs"].empty());
    for (const auto& r : j["runs"]) {
        for (const char* k : {"preset", "technique", "setting", "elevation_deg", "ms_per_mpix", "ms_per_mpix_iqr",
                              "time_ratio_to_flat", "error_texels", "miss_fraction", "overshoot_fraction",
                              "undershoot_fraction"})
            ASSERT_TRUE(r.contains(k)) << k;
        for (const char* k : {"p50", "p99", "max"}) ASSERT_TRUE(r["error_texels"][k].is_number()) << k;
        // The same error in screen pixels (core/screen_error.h), over the pixels with a B whose
        // footprint is not singular: together with the undefined ones, every pixel with a B.
        ASSERT_TRUE(r.contains("error_px"));
        for (const char* k : {"p50", "p99", "max"}) ASSERT_TRUE(r["error_px"][k].is_number()) << k;
        EXPECT_LE(r["error_px"]["p50"].get<double>(), r["error_px"]["p99"].get<double>());
        EXPECT_LE(r["error_px"]["p99"].get<double>(), r["error_px"]["max"].get<double>());
        EXPECT_EQ(r["error_px"]["pixels"].get<long long>() + r["error_px"]["undefined_pixels"].get<long long>(),
                  r["pixels"].get<long long>());
        EXPECT_GT(r["ms_per_mpix"].get<double>(), 0.0);
        // The portable cost: flat reads nothing; every other technique reads the height map at least
        // once a pixel; the tail is no lower than the mean's floor and the max no lower than p99.
        for (const char* k : {"fetches_per_pixel", "iterations_per_pixel"}) {
            ASSERT_TRUE(r.contains(k)) << k;
            const double mean = r[k]["mean"], p99 = r[k]["p99"], max = r[k]["max"];
            EXPECT_GE(max, p99) << k;
            EXPECT_GE(max, mean) << k;
            EXPECT_GE(p99, 0.0) << k;
            // Each pixel charged its group's slowest (core/bench_stats.h groupMaxMean): no less
            // than the mean, and an 8 x 4 group (four 4 x 2 groups) no less than a 4 x 2 one; no
            // more than the max.
            ASSERT_TRUE(r[k].contains("group_max_8") && r[k].contains("group_max_32")) << k;
            const double g8 = r[k]["group_max_8"], g32 = r[k]["group_max_32"];
            EXPECT_GE(g8, mean - 1e-9) << k;
            EXPECT_GE(g32, g8 - 1e-9) << k;
            EXPECT_LE(g32, max + 1e-9) << k;
        }
        const double fetches = r["fetches_per_pixel"]["mean"];
        if (r["technique"] == "flat") EXPECT_EQ(fetches, 0.0);
        else EXPECT_GE(fetches, 1.0) << r["technique"];
    }
    // Swim and flattening per degree (core/swim.h): flat is all flattening, no swim; exact maxmip
    // neither (below 1e-3 texel per degree at every quick elevation).
    for (const auto& r : j["runs"]) {
        ASSERT_TRUE(r.contains("swim") && r.contains("flattening")) << r["technique"];
        EXPECT_GT(r["swim"]["samples"].get<long long>(), 0);
        const double swim = r["swim"]["texels_per_deg"]["p99"], flat = r["flattening"]["texels_per_deg"]["p50"];
        if (r["technique"] == "flat") {
            EXPECT_EQ(swim, 0.0);
            EXPECT_GT(flat, 0.0);
        }
        if (r["technique"] == "maxmip" && r["setting"].value("maxmip_lod_px", 0) == 0) {
            EXPECT_LT(swim, 1e-3);
            EXPECT_LT(r["flattening"]["texels_per_deg"]["p99"].get<double>(), 1e-3);
        }
    }
    ASSERT_FALSE(j["frontier_px"].empty());
    for (const auto& f : j["frontier_px"]) EXPECT_TRUE(f["error_px"]["p99"].is_number());
    ASSERT_FALSE(j["frontier"].empty());
    for (const auto& f : j["frontier"])
        for (const char* k : {"technique", "setting", "error_texels", "time_ratio_to_flat"}) EXPECT_TRUE(f.contains(k)) << k;
    EXPECT_TRUE(fs::exists(outDir() / "quick.png"));
    EXPECT_TRUE(fs::exists(outDir() / "quick.md"));
}

std::string joined(const nlohmann::json& values) {
    std::string out;
    for (const auto& v : values) {
        if (!out.empty()) out += ',';
        out += nlohmann::json(v.get<double>()).dump();
    }
    return out;
}

// Every sampled pixel of every run: the bench measured the GPU's uv and counts; the CPU twin on the
// same To and E (probeFragment, what `plab probe` prints) agrees within the twin tolerance (1e-3
// texels, tests/gl/twin_test.cpp) and on the counts exactly. In process for all of them (every run's three),
// and through `plab probe` itself for one pixel of each technique below 30 degrees.
// --replot reads the runs with the same conversion the run wrote them with (cmd_bench.cpp's one
// to_json / from_json pair): written back, every run, the machine and the frontiers drawn from
// them are what the run wrote.
TEST(Bench, ReplotWritesTheRunsBackAsRead) {
    const auto& j = quickRun();
    const fs::path d = outDir();
    const Output r = plab("bench --replot " + (d / "quick.json").string() + " --json " + (d / "replot.json").string());
    ASSERT_EQ(r.status, 0) << r.out;
    std::ifstream in(d / "replot.json");
    const nlohmann::json back = nlohmann::json::parse(in);
    ASSERT_EQ(back["runs"].size(), j["runs"].size());
    for (size_t i = 0; i < j["runs"].size(); ++i) EXPECT_EQ(back["runs"][i], j["runs"][i]) << "run " << i;
    for (const char* key : {"plab_bench", "machine", "frontier", "frontier_by_fetches", "frontier_px"})
        EXPECT_EQ(back[key], j[key]) << key;
    const Output same = plab("bench --replot " + (d / "quick.json").string() + " --json " + (d / "quick.json").string());
    EXPECT_EQ(same.status, 2) << same.out;
}

TEST(Bench, PerPixelErrorsAgreeWithProbe) {
    const auto& j = quickRun();
    const std::string presetPath = std::string(PLAB_SOURCE_DIR) + "/presets/bench/smooth.json";
    const plab::LoadedScene scene = plab::loadScene(presetPath);
    const plab::ExactHitSolver solver(scene.heightMap, scene.preset.wrap);
    int checked = 0;
    std::set<std::string> probedByCli;
    for (const auto& r : j["runs"]) {
        const std::string technique = r["technique"];
        const auto kind = plab::techniqueFromName(technique);
        ASSERT_TRUE(kind) << technique;
        plab::TechniqueSettings settings = scene.preset.technique;
        std::string options;
        for (auto it = r["setting"].begin(); it != r["setting"].end(); ++it) {
            const plab::SettingInfo* info = plab::findSetting(it.key());
            ASSERT_NE(info, nullptr) << it.key();
            info->set(settings, it.value().get<int>());
            std::string opt = it.key();
            std::replace(opt.begin(), opt.end(), '_', '-');
            options += " --" + opt + " " + it.value().dump();
        }
        for (const auto& s : r["samples"]) {
            const glm::vec2 To(s["to"][0].get<float>(), s["to"][1].get<float>());
            const glm::vec3 E(s["eye"][0].get<float>(), s["eye"][1].get<float>(), s["eye"][2].get<float>());
            const auto& f = s["footprint"];
            const glm::vec4 footprint(f[0].get<float>(), f[1].get<float>(), f[2].get<float>(), f[3].get<float>());
            const plab::ProbeResult p = plab::probeFragment(settings, solver, To, E, {*kind}, footprint);
            const plab::ProbedTechnique& t = p.techniques.at(0);
            const std::string where = technique + options + " at " + s.dump();
            ASSERT_TRUE(t.errorTexels) << where;
            EXPECT_NEAR(*t.errorTexels, s["error_texels"].get<double>(), 2e-3) << where;
            EXPECT_EQ(t.result.fetches, s["fetches"].get<int>()) << where;
            EXPECT_EQ(t.result.iterations, s["iterations"].get<int>()) << where;
            ++checked;
            if (r["elevation_deg"].get<double>() > 30 || !probedByCli.insert(technique).second) continue;
            const std::string args =
                "probe " + presetPath + " --technique " + technique + " --uv " + joined(s["to"]) + " --eye " + joined(s["eye"]) +
                " --footprint " + joined(s["footprint"]) + options;
            const Output cli = plab(args);
            ASSERT_EQ(cli.status, 0) << args << "\n" << cli.out;
            const nlohmann::json probed = nlohmann::json::parse(cli.out);
            const nlohmann::json& c = probed["techniques"][technique];
            EXPECT_EQ(c["error_texels"].get<double>(), *t.errorTexels) << args;
            EXPECT_EQ(c["fetches"], t.result.fetches) << args;
            EXPECT_EQ(c["iterations"], t.result.iterations) << args;
        }
    }
    // The sweep's own count: every setting of the quick sweep at every quick elevation, three
    // sampled pixels each (measure.h: (W/2, H/4), (W/2, H/2), (W/5, 3H/4), all on the plane).
    const size_t runs = plab::benchSweep(true).size() * plab::benchElevations(true).size();
    EXPECT_EQ(j["runs"].size(), runs);
    EXPECT_EQ(checked, int(runs) * 3);
    EXPECT_EQ(probedByCli.size(), 10u);
}

// More steps never make POM worse on a smooth map: at each elevation of the quick sweep, the p99
// error of POM's larger max_steps is no larger than that of its smaller one.
TEST(Bench, MorePomStepsNeverRaiseP99OnTheSmoothMap) {
    const auto& j = quickRun();
    std::map<double, std::map<int, double>> p99;  // elevation -> max_steps -> p99
    for (const auto& r : j["runs"])
        if (r["technique"] == "pom")
            p99[r["elevation_deg"].get<double>()][r["setting"]["max_steps"].get<int>()] =
                r["error_texels"]["p99"].get<double>();
    ASSERT_EQ(p99.size(), plab::benchElevations(true).size());
    for (const auto& [elevation, bySteps] : p99) {
        ASSERT_GE(bySteps.size(), 2u) << elevation;
        double previous = 1e300;
        for (const auto& [steps, error] : bySteps) {
            EXPECT_LE(error, previous) << "pom max_steps=" << steps << " at " << elevation << " deg";
            previous = error;
        }
    }
}

// --view preset: the receding floor seen by its own perspective camera; every run's errors also in
// the four bands of the pixels' own elevation, which hold pixels (the scene spans about 60 to 3
// degrees) and no more than the run has; exact maxmip stays exact in every band, in px too.
TEST(Bench, PresetViewReportsTheErrorsByThePixelsOwnElevation) {
    const fs::path d = outDir();
    const Output r = plab(fmt::format("bench {} --view preset --size 96x96 --frames 1 --techniques pom,maxmip --json {}",
                                      plab::test::presetPath("scenes/receding_floor.json"), (d / "preset_view.json").string()));
    ASSERT_EQ(r.status, 0) << r.out;
    std::ifstream in(d / "preset_view.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["machine"]["view"], "preset");
    ASSERT_FALSE(j["runs"].empty());
    for (const auto& run : j["runs"]) {
        ASSERT_EQ(run["bands"].size(), 4u);
        long long inBands = 0;
        for (const auto& b : run["bands"]) {
            EXPECT_GT(b["pixels"].get<long long>(), 0) << b["elevation_deg"].dump();
            inBands += b["pixels"].get<long long>();
            if (run["technique"] == "maxmip") {
                EXPECT_LT(b["error_texels"]["p99"].get<double>(), 1e-3);
                EXPECT_LT(b["error_px"]["p99"].get<double>(), 1e-2);
            }
        }
        EXPECT_LE(inBands, run["pixels"].get<long long>());
        EXPECT_GT(inBands, run["pixels"].get<long long>() / 2);
        EXPECT_EQ(run["elevation_deg"], 31.0);  // the camera's
    }
}

TEST(Bench, TechniquesAndCostChooseWhatIsSweptAndRanked) {
    const fs::path d = outDir();
    const std::string preset = fs::path(PLAB_SOURCE_DIR) / "presets" / "bench" / "smooth.json";
    const Output r = plab(fmt::format("bench --quick {} --techniques steep,pom --cost fetches --json {} --markdown {}", preset,
                                      (d / "two.json").string(), (d / "two.md").string()));
    ASSERT_EQ(r.status, 0) << r.out;
    std::ifstream in(d / "two.json");
    const auto j = nlohmann::json::parse(in);
    std::set<std::string> seen;
    for (const auto& run : j["runs"]) seen.insert(run["technique"].get<std::string>());
    EXPECT_EQ(seen, (std::set<std::string>{"flat", "steep", "pom"}));  // flat: the time reference
    // Ranked by fetches, the frontier's costs rise along it.
    std::ifstream md(d / "two.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("Frontier by fetches"), std::string::npos) << text;
    double last = -1;
    for (const auto& f : j["frontier_by_fetches"]) {
        EXPECT_GE(f["fetches_per_pixel"].get<double>(), last);
        last = f["fetches_per_pixel"];
    }
    const Output bad = plab("bench --quick --techniques steep,nope");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.out.find("nope"), std::string::npos) << bad.out;
}

TEST(Bench, FlatOnATiltedPlaneIsOffByTheAnalyticOffset) {
    // h(u) = u-ramp in a 256 x 4 map under clamp: texel i = i / 255, exact in 8 bits, so between
    // the first and last texel centres h = (256 u - 0.5) / 255 exactly: a tilted plane of slope
    // a = 256/255 per uv unit, offset b = -0.5/255.
    const fs::path d = outDir() / "tilted";
    fs::create_directories(d);
    plab::Image ramp(256, 4, 1);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 256; ++x) ramp.at(x, y, 0) = float(x) / 255.0f;
    plab::writePng8(ramp, (d / "ramp.png").string());
    const double s = 0.05, r = 0.5, a = 256.0 / 255.0, b = -0.5 / 255.0;
    std::ofstream(d / "tilted.json") << R"({"plab_preset": 1, "wrap": "clamp",
        "technique": {"name": "flat", "height_scale": 0.05, "reference_plane": 0.5},
        "height_map": {"file": "ramp.png"}, "mesh": {"kind": "plane", "uv_scale": [1, 1]}})";
    const Output run = plab("bench --quick " + (d / "tilted.json").string() + " --json " + (d / "tilted-bench.json").string());
    ASSERT_EQ(run.status, 0) << run.out;
    std::ifstream in(d / "tilted-bench.json");
    const auto j = nlohmann::json::parse(in);
    int checked = 0;
    for (const auto& rj : j["runs"]) {
        if (rj["technique"] != "flat") continue;
        for (const auto& smp : rj["samples"]) {
            const double u = smp["to"][0], v = smp["to"][1];
            const double ex = smp["eye"][0], ey = smp["eye"][1], ez = smp["eye"][2];
            // The ray p(z) = To + z E.xy/E.z meets z = s (a u + b - r) at
            // z = s (a To.u + b - r) / (1 - s a E.x/E.z); B is inside the ramp's linear part here.
            const double z = s * (a * u + b - r) / (1.0 - s * a * ex / ez);
            const double bu = u + z * ex / ez, bv = v + z * ey / ez;
            if (bu < 0.5 / 256 + 1e-3 || bu > 1 - 0.5 / 256 - 1e-3) continue;
            const double expected = std::hypot((bu - u) * 256, (bv - v) * 4);
            EXPECT_NEAR(smp["error_texels"].get<double>(), expected, 1e-3 + 1e-4 * expected) << smp.dump();
            ++checked;
        }
    }
    EXPECT_GE(checked, 5);
}

}  // namespace
