// `plab [edit] [PRESET] [--frames N] [--screenshot FILE]`: the live editor's options, checked here
// and handed to the editor (app/editor/editor.h), which does the rest.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "cli/common.h"
#include "core/error_budget.h"
#include "core/limits.h"
#include "editor/editor.h"
#include "ui/math_view.h"

namespace plab::cli {
namespace {

struct EditArgs {
    editor::EditorOptions editor;
    SizeOption window{1280, 720};
    std::vector<int> pinPixel;  // X,Y
};

std::string defaultPresetPath() {
    if (std::filesystem::exists("presets/default.json")) return "presets/default.json";
    return std::string(PLAB_SOURCE_DIR) + "/presets/default.json";
}

int runEdit(const EditArgs& args, const GlobalOptions& global) {
    editor::EditorOptions o = args.editor;
    if (o.frames < 0) throw UsageError("--frames must be >= 0");
    if (o.idleTestSeconds < 0.0 || o.idleTestSeconds > 3600.0)
        throw UsageError("--idle-test must be in [0, 3600] seconds");
    o.windowSize = sizeOf(args.window);
    if (!args.pinPixel.empty()) o.pinPixel = glm::ivec2(args.pinPixel[0], args.pinPixel[1]);
    if (o.preset.empty()) o.preset = defaultPresetPath();
    o.shaders = global.shaders;
    try {
        return editor::runEditor(o);
    } catch (const editor::OptionError& e) {
        throw UsageError(e.what());
    }
}

}  // namespace

void registerEdit(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<EditArgs>();
    CLI::App* sub = app.add_subcommand("edit", "The live editor (GLFW window; needs a display)");
    sub->add_option("preset", opts->editor.preset, "Preset to open (default: presets/default.json)");
    sub->add_option("--frames", opts->editor.frames, "Draw N frames (continuously), then exit");
    sub->add_option("--screenshot", opts->editor.screenshot,
                    "Save the last frame (whole window) to this PNG; without --frames, the first frame after each "
                    "shader reload");
    addSizeOption(sub, "--window", opts->window, "Window size (default 1280x720)");
    sub->add_option("--idle-test", opts->editor.idleTestSeconds,
                    "Stay idle for SECONDS after start-up, print `frames drawn: N` (frames drawn meanwhile), exit");
    sub->add_flag("--log-reloads", opts->editor.logReloads, "Print shader reload events (steady-clock ns) to stdout");
    sub->add_option("--save-as", opts->editor.saveAs, "With --frames: save the preset to this file after the last frame");
    sub->add_flag("--spin", opts->editor.spin, "Turn the camera 1 degree a frame (with --frames: frame timing)");
    addNumbersOption(sub, "--pin-pixel", opts->pinPixel, 2, "X,Y: pin this viewport pixel for the math panels (0,0 = top left)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--show", opts->editor.show,
                    "Open math panels (comma-separated): " + ui::panelNameList());
    sub->add_flag("--log-probe", opts->editor.logProbe, "Print the probed pixel's GPU and CPU answers, heat-map and accuracy "
                                                 "numbers to stdout when computed");
    sub->add_flag("--run-accuracy", opts->editor.runAccuracy, "Run the accuracy check once at start-up");
    sub->add_flag("--run-cheapest", opts->editor.runCheapest,
                  "Press the accuracy panel's \"cheapest that meets\" button once at start-up (applies the setting)");
    sub->add_option("--error-budget", opts->editor.errorBudgetTexels,
                    "TEXELS: that button's p99 budget (default " + describe(kDefaultErrorBudget) + ")")
        ->check(CLI::Range(0.001, 1000.0));
    sub->add_option("--edit-shader", opts->editor.editShader,
                    "Open the shader editor on FILE (one of the variant's shaders; relative to the shader directory)");
    sub->add_option("--append-shader-line", opts->editor.appendShaderLine,
                    "Scripted: append TEXT as a line to the shader editor's buffer once the editor is ready");
    sub->add_flag("--save-shader", opts->editor.saveShader, "Scripted: then save the buffer through the editor's save path");
    sub->add_option("--toggle-effect", opts->editor.toggleEffects,
                    "Scripted: toggle these effects or debug views (comma-separated) in the preset once ready, "
                    "as the Variants panel does");
    sub->add_option("--frame-limit", opts->editor.frameLimitSeconds,
                    "A rebuilt shader program must draw a frame at the viewport's size within SECONDS in a trial "
                    "process before it replaces the last good one (default 2; 0 = no trial)")
        ->check(CLI::Range(0.0, 600.0));
    sub->add_option("--trial", opts->editor.trial,
                    "How the frame trial runs: warm (one process for the session; the frame the editor draws "
                    "next, then the full one) or spawn (a `plab render` process per save); default warm")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, editor::EditorOptions::Trial>{{"warm", editor::EditorOptions::Trial::Warm},
                                                                {"spawn", editor::EditorOptions::Trial::Spawn}},
            CLI::ignore_case));
    sub->add_option("--frame-budget", opts->editor.frameBudgetMs,
                    "While the view changes, render the viewport at the resolution that keeps a frame within MS "
                    "milliseconds (default 33); full resolution once it settles")
        ->check(CLI::Range(kFrameBudgetRange.min, kFrameBudgetRange.max));
    sub->add_option("--random-edits", opts->editor.randomEdits,
                    "Load test: once ready, make N random edits as the controls do (a frame every 100), check "
                    "every target for non-finite values, print memory, exit (3 on a non-finite value)")
        ->check(CLI::Range(0, 1000000));
    sub->add_option("--seed", opts->editor.randomEditSeed, "Seed of --random-edits (default 1)");
    sub->add_flag("--undo-all", opts->editor.undoAll,
                  "With --random-edits: then undo every step and check the document is the opened one (not "
                  "dirty), redo every step and check it is the edited one; exit 3 if not");
    sub->add_flag("--watch-polling", opts->editor.watchPolling, "Watch shaders by polling mtime+size instead of inotify");
    sub->callback([opts, &global, &exitCode] { exitCode = runEdit(*opts, global); });
}

}  // namespace plab::cli
