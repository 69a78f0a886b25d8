// The live editor: a GLFW window with the scene, Dear ImGui panels (controls, math views, shader
// editor, variants) and hot reload of the shaders. Its own layer (plab_editor) over ui, platform,
// gl, io and core; `plab edit` (app/cli/cmd_edit.cpp) only parses the options and calls runEditor.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/vec2.hpp>

#include "core/error_budget.h"

namespace plab::editor {

// An option that names something the editor does not have (a panel, a shader file, an effect):
// one line, which the command line reports as bad input (exit 2).
struct OptionError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

inline constexpr int kEditorFailure = 3;  // no display, no GL context, a scripted save failed

struct EditorOptions {
    std::string preset;                  // the preset to open (the caller picks the default)
    std::optional<std::string> shaders;  // shader directory (findShaderDir's order when unset)
    int frames = 0;                      // draw this many frames, then exit (0: until closed)
    std::string screenshot;
    glm::ivec2 windowSize{1280, 720};
    double idleTestSeconds = 0.0;
    bool logReloads = false;
    bool watchPolling = false;
    std::string saveAs;  // scripted runs: save the preset here after the last frame (as Ctrl+S would)
    bool spin = false;   // scripted orbit: the camera turns 1 degree a frame (frame timing)
    std::optional<glm::ivec2> pinPixel;  // a viewport pixel pinned from the start (0,0 = top left)
    std::string show;                    // math panels open from the start (ui::applyShowList)
    bool logProbe = false;               // print the probed pixel's GPU and CPU answers when computed
    bool runAccuracy = false;            // run the accuracy check once at start-up
    bool runCheapest = false;            // press the accuracy panel's "cheapest that meets" once at start-up
    double errorBudgetTexels = kDefaultErrorBudget.value;  // that button's p99 budget, texels (the panel's starting value)
    std::string editShader;              // open the shader editor on this file (one of the variant's)
    std::string appendShaderLine;        // scripted: append this line to the shader editor's buffer
    bool saveShader = false;             // scripted: then save it through the panel's save path
    std::string toggleEffects;           // scripted: "NAME,..." toggled in the Variants panel once ready
    int randomEdits = 0;                 // load test: this many random edits once ready, then exit
    uint32_t randomEditSeed = 1;
    // Load test: the edits in steps (each batch settles into one step of the document's history),
    // then every step undone (the document must be the opened one again, not dirty) and redone
    // (the edited one again), each through the renderer as Ctrl+Z / Ctrl+Shift+Z would.
    bool undoAll = false;
    // Hot reload tries a rebuilt program first in a child process (a draw cannot be interrupted on
    // llvmpipe): "a frame must finish within" this many seconds, or the last good program is kept
    // and the failure is listed at the changed files. 0: no trial, the rebuilt program replaces
    // the last good one at once.
    double frameLimitSeconds = 2.0;
    // How: Warm (platform/warm_trial.h, the default): one child kept for the session tries the
    // frame the editor draws next (its reduced size), then the full one, while the editor compiles
    // the same program; Spawn (platform/frame_trial.h): `plab render` of the full frame in a new
    // process per save, the program built only once it passed (the old way, kept to compare).
    enum class Trial { Warm, Spawn };
    Trial trial = Trial::Warm;
    // While the camera, a control or the shaders change, the viewport renders at a reduced
    // resolution chosen to keep a frame within this many milliseconds (core/frame_budget.h).
    double frameBudgetMs = 33.0;
};

// Opens the preset and runs the editor until its window closes (or `frames` are drawn). Returns
// 0, or kEditorFailure (no display, no context); throws OptionError, PresetError and ImageError.
int runEditor(const EditorOptions& options);

}  // namespace plab::editor
