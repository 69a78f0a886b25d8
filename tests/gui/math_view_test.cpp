// The "seeing the math" panels in the real editor under Xvfb: the probe's answer at a pinned pixel
// equals the GPU's uv there (and `plab probe --pixel` agrees on the same pixel), and screenshots
// show the eye-vector gizmo, the cross-section, the pin marker and the error heat map by their
// characteristic colours, absent from a run without them.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "io/image_io.h"
#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;

// A pixel of the viewport with the eye and cross-section panes open beside and below it (a
// 468x351 viewport in a 1280x720 window: the scene area's 934x701 halved, so this is the point
// 470,420 was with no pane open).
const int kPinX = 235, kPinY = 210;
const std::string kPin = std::to_string(kPinX) + "," + std::to_string(kPinY);

using CommandResult = plab::test::CommandOutput;

CommandResult runShell(const std::string& cmd) { return plab::test::runCommand(cmd); }

fs::path scratch(const std::string& name) { return plab::test::scratchDir("gui", name); }

std::string preset(const char* name) { return plab::test::presetPath(name); }

std::string editor(const std::string& args) {
    return std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + preset("pom_grazing_noise.json") +
           " --window 1280x720 --frames 5 --log-probe --log-reloads " + args;
}

double numberAfter(const std::string& text, const std::string& key, int index = 0) {
    const std::regex re(key + "=([-+0-9.eE]+)(?:,([-+0-9.eE]+))?(?:,([-+0-9.eE]+))?");
    std::smatch m;
    if (!std::regex_search(text, m, re) || !m[index + 1].matched) return NAN;
    return std::stod(m[index + 1]);
}

struct Rect {
    int x = 0, y = 0, w = 0, h = 0;
};
// From the editor's "pane NAME X,Y WxH" line (written with a screenshot).
std::optional<Rect> paneOf(const std::string& log, const std::string& name) {
    std::smatch m;
    if (!std::regex_search(log, m, std::regex("pane " + name + R"( (\d+),(\d+) (\d+)x(\d+))"))) return std::nullopt;
    return Rect{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
}

// Pixels within `tol` (per channel, 0..1) of an sRGB 8-bit colour.
int countColour(const plab::Image& im, Rect r, std::array<int, 3> rgb, float tol = 0.05f) {
    int n = 0;
    for (int y = std::max(r.y, 0); y < std::min(r.y + r.h, im.height); ++y)
        for (int x = std::max(r.x, 0); x < std::min(r.x + r.w, im.width); ++x) {
            bool near = true;
            for (int c = 0; c < 3; ++c) near &= std::abs(im.at(x, y, c) - float(rgb[size_t(c)]) / 255.0f) <= tol;
            n += near ? 1 : 0;
        }
    return n;
}

TEST(MathView, ProbeAtAPinnedPixelEqualsTheGpuAndPlabProbe) {
    const fs::path dir = scratch("math_probe");
    const std::string saved = (dir / "saved.json").string();
    const CommandResult r = runShell(editor(std::string("--pin-pixel ") + kPin + " --show eye,cross-section --save-as " + saved));
    ASSERT_EQ(r.status, 0) << r.out;
    std::smatch line;
    ASSERT_TRUE(std::regex_search(r.out, line, std::regex("probe pixel=" + kPin + " viewport=(\\d+)x(\\d+) technique=pom [^\\n]*")))
        << r.out;
    const std::string probe = line.str();
    // The CPU twin at the GPU's To and E gives the GPU's uv and step count.
    EXPECT_NEAR(numberAfter(probe, "gpu_uv", 0), numberAfter(probe, "cpu_uv", 0), 1e-5) << probe;
    EXPECT_NEAR(numberAfter(probe, "gpu_uv", 1), numberAfter(probe, "cpu_uv", 1), 1e-5) << probe;
    EXPECT_EQ(numberAfter(probe, "gpu_steps"), numberAfter(probe, "cpu_steps")) << probe;
    EXPECT_GT(numberAfter(probe, "section_samples"), 2) << "the cross-section holds pom's fetches";
    // Grazing: plain parallax overshoots B there (Figure 7), by more than a texel.
    EXPECT_GT(numberAfter(probe, "tn_signed_error_texels"), 1.0) << probe;
    // The same pixel of `plab render` at the viewport's size: the same fragment, the same answer.
    const std::string size = std::string(line[1]) + "x" + std::string(line[2]);
    const CommandResult cli = runShell(std::string(PLAB_EXE) + " probe " + saved + " --pixel " + kPin + " --size " +
                                       size + " --technique pom");
    ASSERT_EQ(cli.status, 0) << cli.out;
    const std::regex gpuUv(R"re("gpu"[^}]*"uv":\s*\[\s*([-0-9.eE]+),\s*([-0-9.eE]+)\s*\])re");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(cli.out, m, gpuUv)) << cli.out;
    EXPECT_NEAR(std::stod(m[1]), numberAfter(probe, "gpu_uv", 0), 1e-5) << cli.out;
    EXPECT_NEAR(std::stod(m[2]), numberAfter(probe, "gpu_uv", 1), 1e-5) << cli.out;
}

TEST(MathView, ScreenshotsShowTheGizmoTheSectionThePinAndTheHeatMap) {
    const fs::path dir = scratch("math_panels");
    const std::string plain = (dir / "plain.png").string(), shown = (dir / "shown.png").string(),
                      heat = (dir / "heat.png").string();
    ASSERT_EQ(runShell(editor("--screenshot " + plain)).status, 0);
    const CommandResult r = runShell(editor(std::string("--pin-pixel ") + kPin + " --show eye,cross-section --screenshot " + shown));
    ASSERT_EQ(r.status, 0) << r.out;
    const CommandResult h = runShell(editor("--show heatmap-error --screenshot " + heat));
    ASSERT_EQ(h.status, 0) << h.out;
    const plab::Image a = plab::readImage(plain), b = plab::readImage(shown), c = plab::readImage(heat);
    std::smatch vpm;
    ASSERT_TRUE(std::regex_search(r.out, vpm, std::regex(R"(viewport (\d+),(\d+) (\d+)x(\d+))"))) << r.out;
    const Rect vp{std::stoi(vpm[1]), std::stoi(vpm[2]), std::stoi(vpm[3]), std::stoi(vpm[4])};
    // Eye window (its pane, right of the viewport): E's yellow arrow and T's red one.
    const auto eyePane = paneOf(r.out, "eye");
    ASSERT_TRUE(eyePane) << r.out;
    const Rect eye = *eyePane;
    EXPECT_GT(countColour(b, eye, {255, 230, 60}), 40) << "E arrow";
    EXPECT_GT(countColour(b, eye, {235, 80, 80}), 20) << "T arrow";
    EXPECT_LT(countColour(a, eye, {255, 230, 60}), 5);
    // Cross-section (its pane, below the viewport): the ray (yellow), B (green), pom's samples (magenta), relief.
    const auto sectionPane = paneOf(r.out, "cross-section");
    ASSERT_TRUE(sectionPane) << r.out;
    const Rect section = *sectionPane;
    EXPECT_GT(countColour(b, section, {255, 230, 60}), 200) << "eye ray";
    EXPECT_GT(countColour(b, section, {60, 230, 120}), 20) << "B";
    EXPECT_GT(countColour(b, section, {240, 80, 240}), 40) << "samples";
    EXPECT_GT(countColour(b, section, {120, 105, 90}, 0.02f), 5000) << "relief profile";
    EXPECT_LT(countColour(a, section, {60, 230, 120}), 5);
    // The pin marker around the pinned pixel.
    const Rect pin{vp.x + kPinX - 16, vp.y + kPinY - 16, 33, 33};
    EXPECT_GT(countColour(b, pin, {255, 60, 220}, 0.08f), 30) << "pin marker";
    EXPECT_LT(countColour(a, pin, {255, 60, 220}, 0.08f), 3);
    // Error heat map: the viewport's surface takes the ramp's colours (the plain run has none of its
    // dark-blue low end), and the legend sits at the viewport's bottom left. No pane is open in
    // these two runs: their viewport is the whole scene area.
    std::smatch hvm;
    ASSERT_TRUE(std::regex_search(h.out, hvm, std::regex(R"(viewport (\d+),(\d+) (\d+)x(\d+))"))) << h.out;
    const Rect view{std::stoi(hvm[1]), std::stoi(hvm[2]), std::stoi(hvm[3]), std::stoi(hvm[4])};
    EXPECT_GT(countColour(c, view, {48, 18, 59}, 0.08f), 2000) << "error ~ 0: the ramp's first colour";
    EXPECT_LT(countColour(a, view, {48, 18, 59}, 0.08f), 200);
    const Rect legend{view.x, view.y + view.h - 60, 240, 60};
    EXPECT_GT(countColour(c, legend, {217, 26, 13}, 0.1f), 20) << "legend's hot end";
    EXPECT_NE(h.out.find("heatmap error"), std::string::npos) << h.out;
}

// The swim heat map (core/swim.h swimField, on a worker once the frame is full size): on the grazing
// noise preset POM swims somewhere, every sample's value is finite or counted undefined, and the
// viewport takes the ramp's colours (the plain run has none of its dark-blue low end).
TEST(MathView, TheSwimHeatMapShowsEachSamplesSwimOnScreen) {
    const fs::path dir = scratch("swim_heat");
    const std::string plain = (dir / "plain.png").string(), heat = (dir / "swim.png").string();
    ASSERT_EQ(runShell(editor("--screenshot " + plain)).status, 0);
    const CommandResult h = runShell(editor("--show heatmap-swim --screenshot " + heat));
    ASSERT_EQ(h.status, 0) << h.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(h.out, m, std::regex(R"(heatmap swim (\d+)x(\d+) stride=4 legend=0\.\.1 data_max=([0-9.]+) pixels=(\d+) undefined=(\d+) samples=(\d+))")))
        << h.out;
    EXPECT_GT(std::stod(m[3]), 0.01) << "POM at a grazing view swims somewhere";
    EXPECT_GT(std::stoll(m[4]), 10000) << "surface pixels coloured";
    EXPECT_GT(std::stoll(m[6]), 1000) << "grid samples with a value";
    const plab::Image a = plab::readImage(plain), c = plab::readImage(heat);
    std::smatch vm;
    ASSERT_TRUE(std::regex_search(h.out, vm, std::regex(R"(viewport (\d+),(\d+) (\d+)x(\d+))"))) << h.out;
    const Rect view{std::stoi(vm[1]), std::stoi(vm[2]), std::stoi(vm[3]), std::stoi(vm[4])};
    EXPECT_GT(countColour(c, view, {48, 18, 59}, 0.08f), 2000) << "swim ~ 0: the ramp's first colour";
    EXPECT_LT(countColour(a, view, {48, 18, 59}, 0.08f), 200);
}

// The accuracy check runs over several frames (its exact hits on a worker, one technique a frame):
// while the camera turns (--spin) each change restarts it on the new view, and once the view has
// settled it ends with a row per technique, flat's time ratio 1, and the window drew frames
// meanwhile.
TEST(MathView, TheAccuracyCheckSpansFramesAndRestartsWhenTheViewChanges) {
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " +
                                     preset("pom_grazing_noise.json") +
                                     " --window 960x600 --frames 4 --spin --run-accuracy --log-probe --log-reloads");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("accuracy check: the view changed"), std::string::npos) << r.out;
    std::smatch done;
    ASSERT_TRUE(std::regex_search(r.out, done, std::regex(R"(accuracy check: done in \d+ ms, (\d+) frames drawn meanwhile)")))
        << r.out;
    EXPECT_GE(std::stoi(done[1]), 10) << "one technique a frame, after the exact hits";
    const std::regex row(R"(accuracy (\w+) \S+ p50=\S+ p99=\S+ ms=\S+ ratio=(\S+) frontier=[01])");
    int rows = 0;
    for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), row); it != std::sregex_iterator(); ++it, ++rows)
        if ((*it)[1] == "flat") {
            EXPECT_EQ((*it)[2], "1.000");
        }
    EXPECT_EQ(rows, 10) << r.out;
}

// The accuracy panel's "cheapest that meets N texels" (--run-cheapest presses it): the setting it
// applies is the one `plab tune` chooses over the same view (band 0, the size the editor measured
// at), and the saved document carries it. The sweep runs over several frames; the scripted run
// ends only once it has applied its choice.
TEST(MathView, CheapestThatMeetsTheBudgetIsWhatPlabTuneChoosesForTheView) {
    const fs::path dir = scratch("cheapest");
    const std::string saved = (dir / "saved.json").string();
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " +
                                     preset("bench/smooth.json") + " --window 640x420 --frames 3 --log-reloads" +
                                     " --run-cheapest --error-budget 0.5 --save-as " + saved);
    ASSERT_EQ(r.status, 0) << r.out;
    static const std::regex applied(R"(cheapest: Applied (\S+ \S+) \(p99 [^ ]+ texels, [^ ]+ fetches/px over this view at (\d+)x(\d+))");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, applied)) << r.out;
    const std::string label = m[1], size = std::string(m[2]) + "x" + std::string(m[3]);
    const CommandResult tune = runShell(std::string(PLAB_EXE) + " tune " + preset("bench/smooth.json") +
                                        " --band 0 --max-error 0.5 --size " + size);
    ASSERT_EQ(tune.status, 0) << tune.out;
    EXPECT_NE(tune.out.find("chose " + label + " :"), std::string::npos) << "editor applied " << label << "\n" << tune.out;
    // The document now holds it: the saved preset's technique is the chosen one.
    std::ifstream in(saved);
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string technique = label.substr(0, label.find(' '));
    EXPECT_NE(json.find("\"name\": \"" + technique + "\""), std::string::npos) << json;
}

}  // namespace
