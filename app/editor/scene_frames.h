// The scene's frames, one part of the editor (app/editor/editor.cpp wires it): while the camera, a
// control or the shaders change, the viewport is rendered at the scale the frame governor picks
// (core/frame_budget.h) to keep a frame within the budget; once nothing has changed for the settle
// time, at full resolution (plab render's picture). While the warm trial tries the full frame of an
// adopted program, only the size it passed is drawn (the pin). Timed with glFinish and a steady
// clock (llvmpipe has no meaningful timer queries).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "core/frame_budget.h"

namespace plab {
class Renderer;
}

namespace plab::editor {

class SceneFrames {
public:
    using Clock = std::chrono::steady_clock;

    struct Request {
        bool stale = false;           // the scene changed since the frame on screen
        bool fullResolution = false;  // asked for (a screenshot)
        glm::ivec2 fullSize{1, 1};    // the viewport's
        std::optional<std::pair<glm::ivec2, float>> pin;  // ShaderReload::pin()
    };
    // Renders the scene when the request needs a new frame: a stale scene at the governor's scale
    // (or full resolution when asked; the pin's size while there is one), or the full-resolution
    // frame once a reduced one has settled. Returns whether it rendered; `log` gets the "settled"
    // line when a full frame follows reduced ones.
    bool render(Renderer& renderer, const Request& request, std::string* log);

    // After the whole editor frame: the governor learns from it (not from a sweep's frame).
    void noteFrame(double frameMs, bool sweepFrame);
    ResolutionGovernor& governor() { return mGovernor; }
    const ResolutionGovernor& governor() const { return mGovernor; }

    bool reducedOnScreen() const { return mDrawnScale < 1.0f; }
    // Seconds until the reduced frame on screen has settled (0: now), or nullopt when none is.
    std::optional<double> settleWait(Clock::time_point now) const;
    float drawnScale() const { return mDrawnScale; }
    bool rendered() const { return mRendered; }  // the last render() call rendered
    int reducedFrames() const { return mReducedFrames; }
    float minScale() const { return mMinScale; }
    float medianScale() const;  // of every frame drawn because something changed

private:
    bool settled(Clock::time_point now) const;
    ResolutionGovernor mGovernor;
    float mDrawnScale = 1.0f;       // the scene frame on screen
    Clock::time_point mLastChange;  // the last scene frame drawn for a change
    bool mRendered = false;
    double mSceneMs = 0.0;
    int mReducedFrames = 0;
    float mMinScale = 1.0f;
    std::vector<float> mInteractiveScales;
};

}  // namespace plab::editor
