// A real client draws the export (issue: the tuned shader into engines): `plab export --format
// glsl-es --data` of three presets (pom on lit bricks with the height gradient, maxmip with its
// pyramid in a 2D texture, a normal-mapped texture set), and the function export of a fourth
// (`--function`: plabShiftedUv inside the client's own unlit material), drawn by three.js (the version pinned in
// tests/web/package-lock.json, installed with `npm ci` under the build folder) through WebGL2 in
// headless Chromium (Debian's, software WebGL through SwiftShader), from nothing but the exported
// files (tests/web/client.mjs), read back and compared with `plab render` of the same preset.
//
// Tolerance: two different software rasterisers (llvmpipe through OSMesa, SwiftShader through
// ANGLE), two mipmap generators for the albedo and two float pipelines: at most 1% of the pixels
// may differ by more than 24/255 in a channel (a relief edge or a layer one sample over), and the
// mean difference must stay under 1/255. A picture drawn wrong (a flipped texture, a wrong
// uniform, a missing structure) moves far more than that.
//
// Chromium that cannot start at all skips the test with one line; Chromium without WebGL2 fails it.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/image_io.h"
#include "run_command.h"
#include "test_paths.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

constexpr double kPixelThreshold = 24.0 / 255.0;
constexpr double kMaxFailFraction = 0.01;
constexpr double kMaxMeanError = 1.0 / 255.0;

// three.js as the lock pins it, under the build folder: `npm ci` when the installed lock is not
// the source's (the first run, or a changed pin).
fs::path webModules() {
    const fs::path web = fs::path(PLAB_TEST_OUTPUT_DIR).parent_path() / "web";
    const fs::path src = fs::path(PLAB_SOURCE_DIR) / "tests" / "web";
    const bool current = fs::exists(web / "node_modules" / "three" / "package.json") &&
                         readFile(web / "package-lock.json") == readFile(src / "package-lock.json");
    if (!current) {
        fs::create_directories(web);
        for (const char* f : {"package.json", "package-lock.json"})
            fs::copy_file(src / f, web / f, fs::copy_options::overwrite_existing);
        const CommandOutput r =
            runCommand("npm ci --prefix " + web.string() + " --ignore-scripts --no-audit --no-fund --loglevel=error");
        EXPECT_EQ(r.status, 0) << "npm ci: " << r.out;
    }
    return web / "node_modules";
}

Image rgbaFile(const fs::path& path, int width, int height) {
    const std::string bytes = readFile(path);
    Image img(width, height, 3);
    EXPECT_EQ(bytes.size(), size_t(width) * size_t(height) * 4) << path;
    for (size_t i = 0; i < size_t(width) * size_t(height) && i * 4 + 3 < bytes.size(); ++i)
        for (int c = 0; c < 3; ++c) img.pixels[i * 3 + size_t(c)] = float(uint8_t(bytes[i * 4 + size_t(c)])) / 255.0f;
    return img;
}

TEST(WebClient, ThreeJsDrawsTheGlslEsExportAsPlabRendersIt) {
    // The last one through the function export, in the client's own material (no lighting: the
    // preset has no light, so the renderer's colour is the albedo at the technique's uv).
    const char* presets[] = {"default", "maxmip_pillars", "normal_map_tiles", "effect_no_light"};
    const std::string functionCase = "effect_no_light";
    const fs::path dir = scratchDir("web-client", "three");
    std::string cases;
    for (const std::string name : presets) {
        const fs::path caseDir = dir / "cases" / name;
        const std::string preset = presetPath(name + ".json");
        std::string exportArgs = "export ";  // appended, not "literal" + string (GCC 12's -Wrestrict false positive)
        exportArgs += preset;
        exportArgs += " -o " + (caseDir / "shader.frag").string() + " --format glsl-es --data " + (caseDir / "data").string();
        const auto e = runPlab(exportArgs);
        ASSERT_EQ(e.status, 0) << e.out;
        if (name == functionCase) {
            std::string functionArgs = "export ";
            functionArgs += preset;
            functionArgs += " -o " + (caseDir / "function.frag").string() + " --format glsl-es --function";
            const auto f = runPlab(functionArgs);
            ASSERT_EQ(f.status, 0) << f.out;
        }
        std::string renderArgs = "render ";
        renderArgs += preset;
        renderArgs += " -o " + (dir / (name + ".plab.png")).string();
        const auto r = runPlab(renderArgs);
        ASSERT_EQ(r.status, 0) << r.out;
        if (!cases.empty()) cases += ',';
        cases += name;
    }
    const fs::path modules = webModules();
    ASSERT_FALSE(HasFailure());
    const CommandOutput client = runCommand("node " + std::string(PLAB_SOURCE_DIR) + "/tests/web/run.mjs --modules " +
                                            modules.string() + " --root " + (dir / "cases").string() + " --cases " + cases +
                                            " --out " + (dir / "client").string() + " --timeout 240");
    if (client.status == 77) GTEST_SKIP() << client.out.substr(0, client.out.find('\n'));
    ASSERT_EQ(client.status, 0) << client.out;
    for (const char* name : presets) {
        SCOPED_TRACE(name);
        const nlohmann::json info = nlohmann::json::parse(readFile(dir / "client" / (std::string(name) + ".json")));
        const Image actual = rgbaFile(dir / "client" / (std::string(name) + ".rgba"), info["width"], info["height"]);
        const Image rendered = readImage((dir / (std::string(name) + ".plab.png")).string());
        Image expected(rendered.width, rendered.height, 3);
        for (size_t i = 0; i < size_t(rendered.width) * size_t(rendered.height); ++i)
            for (int c = 0; c < 3; ++c)
                expected.pixels[i * 3 + size_t(c)] = rendered.pixels[i * size_t(rendered.channels) + size_t(c)];
        const ImageComparison cmp = compareImages(actual, expected, kPixelThreshold);
        writePng8(actual, (dir / (std::string(name) + ".three.png")).string());
        writePng8(diffImage(actual, expected), (dir / (std::string(name) + ".diff.png")).string());
        std::printf("[web-client] %s: %dx%d, mean %.5f, max %.4f, %.3f%% of pixels past %.0f/255 (pictures in %s)\n", name,
                    actual.width, actual.height, cmp.meanError, cmp.maxError, 100.0 * cmp.failFraction,
                    kPixelThreshold * 255.0, dir.string().c_str());
        EXPECT_FALSE(cmp.sizeMismatch);
        EXPECT_LE(cmp.failFraction, kMaxFailFraction);
        EXPECT_LE(cmp.meanError, kMaxMeanError);
    }
}

}  // namespace
}  // namespace plab::test
