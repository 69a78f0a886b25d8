// The editor's scripted harness, beside the editor rather than inside it (issue 24 item 2): what
// tests and measurements drive a live editor with, the scripted shader edit and effect toggles, the
// load test (`--random-edits N`, with `--undo-all`) and the frame statistics of scripted runs.
// It reaches the editor only through HarnessHost.
#pragma once

#include <string>
#include <vector>

#include "editor/editor.h"
#include "ui/editor_state.h"

namespace plab {
class Renderer;
struct RenderTargets;
}  // namespace plab

namespace plab::ui {
struct ShaderEditor;
}

namespace plab::editor {

class HarnessHost {
public:
    virtual ~HarnessHost() = default;
    virtual ui::EditorState& state() = 0;
    virtual ui::ShaderEditor& shaderEditor() = 0;
    virtual Renderer& renderer() = 0;
    virtual void applyChanges(const ui::Changes& changes) = 0;
    virtual void drawOneFrame() = 0;           // a whole editor frame, nothing captured
    virtual void logLine(const std::string& line) = 0;
    virtual void logShaderEditorEvents() = 0;  // the shader editor's events, logged
    virtual bool stopRequested() const = 0;    // SIGINT / SIGTERM
    virtual void pollEvents() = 0;             // the window's events, without waiting
};

// Values out of place in any target: colour not finite or outside [0, 1] anywhere; depth not
// finite or outside [0, 1] anywhere; on covered pixels (uvTo.x not NaN) a uv, To, E or steps that
// is not finite, a negative step count, and (when the cost is counted) fetches or iterations that
// are not finite or negative.
long long nonFiniteValues(const RenderTargets& t);

// --append-shader-line / --save-shader / --toggle-effect, once the editor is ready. Throws
// OptionError for an effect name that is none.
void runShaderScript(HarnessHost& host, const EditorOptions& options);

// The load test (`--random-edits N`): N edits as the controls make them (ui::RandomEditor), each
// through the editor's own change path, and a frame after every batch of 20 (so one edited state
// in 20 is drawn and read back), with the technique cost counted; every target of that frame
// (colour, uv and To, E and steps, cost, depth) must hold finite values in range. One summary line
// with the resident memory after the first, the middle and the last batch. With `--undo-all` each
// batch settles into one step of the document's history, then every step is undone (the document
// must be the opened one, not dirty) and redone (the edited one), a frame each. Returns 0 or
// kEditorFailure.
int runRandomEdits(HarnessHost& host, const EditorOptions& options);

// Scripted runs' frame times: wall time per frame (swap to swap) and each frame's own work, and
// their summary line, `frames N median_ms= p90_ms= max_ms= ...` (the first two frames, start-up,
// left out).
class FrameStatistics {
public:
    void addFrame(double frameMs) { mFrameMs.push_back(frameMs); }
    void addDraw(double drawMs) { mDrawMs.push_back(drawMs); }
    struct Context {
        int viewportW = 0, viewportH = 0;
        double budgetMs = 0;
        int reducedFrames = 0;
        float minScale = 1.0f;
        int drawn = 0;
        float medianScale = 1.0f;
    };
    // Empty when too few frames were timed.
    std::string summary(const Context& c) const;

private:
    std::vector<double> mFrameMs, mDrawMs;
};

}  // namespace plab::editor
