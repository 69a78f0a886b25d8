// `plab replay [PRESET...] [--out DIR] [--update] [--time-limit S]`: renders each preset and
// compares it with the reference image named by its check block, within that block's tolerances
// (OpenImageIO compare).
// On a mismatch writes <out>/<name>.actual.png and .diff.png and prints their paths; exit 1.
// With no preset named, every *.json under presets/ (recursively). `--update` (re)writes the references and records the renderer string in each preset.
// Each preset's frame has --time-limit seconds; one that does not finish stops replay (exit 3).
// `--junit FILE`: JUnit XML, one test case per preset (what GitLab, Jenkins and GitHub's test
// reporters read); `--shard I/N`: only the presets of shard I (cli/common.h inShard).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

#include "cli/common.h"
#include "cli/frame_deadline.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/preset_io.h"

namespace plab::cli {
namespace fs = std::filesystem;

namespace {
struct ReplayOptions {
    std::vector<std::string> presets;
    std::string out;
    bool update = false;
    double timeLimit = kDefaultFrameTimeLimitSeconds;
    std::string junit;
    ShardOption shard{0, 0};
};

// One preset's outcome, for --junit.
struct CaseResult {
    std::string name, preset, failure, details;  // failure empty: passed
    double seconds = 0.0;
};

// JUnit XML (the de facto schema the CI servers read: testsuites > testsuite > testcase, a
// <failure message=...> child for each failed case), written atomically.
void writeJunit(const std::string& path, const std::vector<CaseResult>& cases, double seconds) {
    pugi::xml_document doc;
    pugi::xml_node suites = doc.append_child("testsuites");
    pugi::xml_node suite = suites.append_child("testsuite");
    size_t failures = 0;
    for (const CaseResult& c : cases) failures += c.failure.empty() ? 0 : 1;
    for (pugi::xml_node n : {suites, suite}) {
        n.append_attribute("tests") = std::to_string(cases.size()).c_str();
        n.append_attribute("failures") = std::to_string(failures).c_str();
        n.append_attribute("errors") = "0";
        n.append_attribute("time") = fmt::format("{:.3f}", seconds).c_str();
    }
    suites.append_attribute("name") = "plab replay";
    suite.prepend_attribute("name") = "plab replay";
    for (const CaseResult& c : cases) {
        pugi::xml_node t = suite.append_child("testcase");
        t.append_attribute("classname") = "plab.replay";
        t.append_attribute("name") = c.name.c_str();
        t.append_attribute("file") = c.preset.c_str();
        t.append_attribute("time") = fmt::format("{:.3f}", c.seconds).c_str();
        if (!c.failure.empty()) {
            pugi::xml_node f = t.append_child("failure");
            f.append_attribute("message") = c.failure.c_str();
            f.append_attribute("type") = "mismatch";
            f.text() = c.details.c_str();
        }
    }
    std::ostringstream out;
    doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
    writeFileAtomically(path, out.str());
}

fs::path defaultPresetDir() {
    return fs::is_directory("presets") ? fs::path("presets") : fs::path(PLAB_SOURCE_DIR) / "presets";
}

std::vector<std::string> defaultPresets() {
    const fs::path dir = defaultPresetDir();
    std::vector<std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw UsageError(fmt::format("{}: no presets (*.json) to replay", dir.string()));
    return files;
}

// The largest channel difference allowed on the renderer a reference was recorded on: 1.5 8-bit
// steps. Measured over all 23 presets, re-rendered on the recording llvmpipe: every pixel 0 or
// exactly 1/255 off; a technique swapped or weakened (tests/cli/cli_test.cpp) moves hundreds of
// pixels by 0.6 or more.
constexpr double kSameRendererMaxError = 1.5 / 255.0;

int runReplay(const ReplayOptions& o, const GlobalOptions& global) {
    checkShard(o.shard);
    std::vector<std::string> presets;
    for (const std::string& p : o.presets.empty() ? defaultPresets() : o.presets)
        if (inShard(p, o.shard)) presets.push_back(p);
    const auto started = std::chrono::steady_clock::now();
    std::vector<CaseResult> cases;
    if (!o.junit.empty() && !o.update) {  // a run that ends early (a frame past its limit) leaves no old report
        std::error_code ec;
        fs::remove(o.junit, ec);
    }
    // Load every preset first: a bad one is an input error (exit 2) before any rendering.
    std::vector<LoadedScene> scenes;
    for (const auto& path : presets) scenes.push_back(loadScene(path));
    Headless gl(global);
    const std::string renderer = gl.renderer.rendererName();
    const fs::path outDir = o.out.empty() ? fs::path(buildOutputDir()) / "replay" : fs::path(o.out);
    int mismatches = 0;
    for (size_t k = 0; k < scenes.size(); ++k) {
        LoadedScene& scene = scenes[k];
        // The file's stem; replaying the whole tree, its path under presets/ ("bench-smooth"), so
        // the actual/diff images of presets in different folders cannot collide.
        std::string name = fs::path(presets[k]).stem().string();
        if (o.presets.empty()) {
            name = fs::relative(fs::path(presets[k]).replace_extension(), defaultPresetDir()).string();
            std::replace(name.begin(), name.end(), '/', '-');
        }
        const auto caseStart = std::chrono::steady_clock::now();
        CaseResult result{name, presets[k], "", "", 0.0};
        const auto record = [&](std::string failure, std::string details) {
            result.failure = std::move(failure);
            result.details = std::move(details);
            result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
            cases.push_back(result);
        };
        gl.renderer.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
        Image color;
        gl.renderer.warmUp();  // the compile is not the frame's: the limit starts after it
        {
            const FrameDeadline deadline(o.timeLimit, presets[k]);
            gl.renderer.render();
            color = gl.renderer.readback(false).color;
        }
        const Image actual = rgbOf(color);

        if (o.update) {
            CheckBlock check = scene.preset.check.value_or(CheckBlock{});
            if (check.reference.empty())
                check.reference = fs::path(presets[k]).replace_extension(".png").string();
            check.renderer = renderer;
            writePng8(actual, check.reference);
            if (!scene.preset.check || scene.preset.check->renderer != renderer) {
                scene.preset.check = check;
                savePreset(scene.preset, presets[k]);
            }
            fmt::print("updated {:<22} -> {}\n", name, check.reference);
            continue;
        }
        if (!scene.preset.check) {
            fmt::print("FAIL {:<22} has no check block (run `plab replay --update {}`)\n", name, presets[k]);
            record(fmt::format("{}: no check block (run `plab replay --update {}`)", presets[k], presets[k]), "");
            ++mismatches;
            continue;
        }
        const CheckBlock& check = *scene.preset.check;
        std::error_code ec;
        if (!fs::is_regular_file(check.reference, ec)) {
            fmt::print("FAIL {:<22} reference {} is missing (run `plab replay --update {}`)\n", name,
                       check.reference, presets[k]);
            record(fmt::format("{}: reference {} is missing", presets[k], check.reference), "");
            ++mismatches;
            continue;
        }
        const Image reference = readImage(check.reference);
        // On the renderer that recorded the reference, a frame is the reference to within one
        // 8-bit step (kSameRendererMaxError); the preset's own, looser tolerances are for another
        // renderer (another Mesa, LLVM or vector width, or a GPU).
        const bool sameRenderer = !check.renderer.empty() && check.renderer == renderer;
        const double failThreshold = sameRenderer ? kSameRendererMaxError : check.failThreshold;
        const ImageComparison c = compareImages(actual, reference, failThreshold);
        const bool pass = !c.sizeMismatch && (sameRenderer ? c.maxError <= kSameRendererMaxError
                                                           : c.failFraction <= check.maxFailFraction &&
                                                                 c.maxError <= check.maxError);
        const std::string numbers =
            c.sizeMismatch ? fmt::format("size {}x{} vs reference {}x{}", actual.width, actual.height,
                                         reference.width, reference.height)
            : sameRenderer ? fmt::format("mean {:.5f} max {:.4f} (<= {:.4f}, the recording renderer) failing {} px",
                                         c.meanError, c.maxError, kSameRendererMaxError, c.failCount)
                           : fmt::format("mean {:.5f} max {:.4f} (<= {}) failing {} px = {:.4f}% (<= {}% over {})",
                                         c.meanError, c.maxError, check.maxError, c.failCount,
                                         100.0 * c.failFraction, 100.0 * check.maxFailFraction,
                                         check.failThreshold);
        fmt::print("{} {:<22} {}\n", pass ? "ok  " : "FAIL", name, numbers);
        if (!check.renderer.empty() && check.renderer != renderer)
            fmt::print("     note: reference made on \"{}\", this is \"{}\"\n", check.renderer, renderer);
        if (!pass) {
            ++mismatches;
            const fs::path actualPath = outDir / (name + ".actual.png");
            const fs::path diffPath = outDir / (name + ".diff.png");
            writePng8(actual, actualPath.string());
            writePng8(diffImage(actual, reference), diffPath.string());
            fmt::print("     actual: {}\n     diff:   {}\n     expected: {}\n", actualPath.string(),
                       diffPath.string(), check.reference);
            record(fmt::format("{}: {} pixels differ ({}); diff image {}", presets[k], c.failCount, numbers,
                               diffPath.string()),
                   fmt::format("actual: {}\ndiff: {}\nexpected: {}\n", actualPath.string(), diffPath.string(),
                               check.reference));
        } else {
            record("", "");
        }
    }
    if (!o.update)
        fmt::print("{} of {} presets match their references\n", scenes.size() - size_t(mismatches), scenes.size());
    if (!o.junit.empty() && !o.update) {
        writeJunit(o.junit, cases, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
        fmt::print("wrote {}\n", o.junit);
    }
    return mismatches ? kExitMismatch : kExitOk;
}
}  // namespace

void registerReplay(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<ReplayOptions>();
    CLI::App* sub = app.add_subcommand("replay", "Render presets and compare them with their reference images");
    sub->add_option("presets", opts->presets, "Preset files (default: every presets/*.json)");
    sub->add_option("--out", opts->out, "Where actual and diff images go on a mismatch (default: build/replay)");
    sub->add_flag("--update", opts->update, "Rewrite the reference images (and record the renderer)");
    addTimeLimitOption(sub, opts->timeLimit, kDefaultFrameTimeLimitSeconds);
    sub->add_option("--junit", opts->junit, "Also write the results as JUnit XML (one test case per preset)");
    addShardOption(sub, opts->shard);
    sub->callback([opts, &global, &exitCode] { exitCode = runReplay(*opts, global); });
}

}  // namespace plab::cli
