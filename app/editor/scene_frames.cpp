// The scene's frames (editor/scene_frames.h).
#include "editor/scene_frames.h"

#include <algorithm>

#include <fmt/format.h>

#include "gl/renderer.h"

namespace plab::editor {

namespace {
double msBetween(SceneFrames::Clock::time_point a, SceneFrames::Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

bool SceneFrames::settled(Clock::time_point now) const { return msBetween(mLastChange, now) >= kDefaultSettleMs; }

std::optional<double> SceneFrames::settleWait(Clock::time_point now) const {
    if (!reducedOnScreen()) return std::nullopt;
    return std::max(0.0, kDefaultSettleMs - msBetween(mLastChange, now)) / 1000.0;
}

bool SceneFrames::render(Renderer& renderer, const Request& q, std::string* log) {
    mRendered = false;
    const Clock::time_point now = Clock::now();
    float scale = 1.0f;
    if (q.stale) {
        mLastChange = now;
        if (!q.fullResolution) scale = mGovernor.interactiveScale();
    } else if (q.pin || !(reducedOnScreen() && (q.fullResolution || settled(now)))) {
        return false;
    }
    if (q.pin) scale = q.pin->second;  // the full frame is still being tried
    renderer.setRenderSize(q.pin ? q.pin->first : scaledSize(q.fullSize, scale));
    const Clock::time_point start = Clock::now();
    renderer.render(true);
    mSceneMs = msBetween(start, Clock::now());
    mRendered = true;
    if (q.stale && !q.fullResolution) mInteractiveScales.push_back(scale);
    if (scale < 1.0f) {
        ++mReducedFrames;
        mMinScale = std::min(mMinScale, scale);
    } else if (reducedOnScreen() && log) {
        *log = fmt::format("settled: full resolution {}x{} after {} reduced frames (lowest scale {:.2f})", q.fullSize.x,
                           q.fullSize.y, mReducedFrames, mMinScale);
    }
    mDrawnScale = scale;
    return true;
}

void SceneFrames::noteFrame(double frameMs, bool sweepFrame) {
    if (mRendered && !sweepFrame) mGovernor.noteFrame(mDrawnScale, mSceneMs, frameMs);
}

float SceneFrames::medianScale() const {
    if (mInteractiveScales.empty()) return 1.0f;
    std::vector<float> s = mInteractiveScales;
    std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(s.size() / 2), s.end());
    return s[s.size() / 2];
}

}  // namespace plab::editor
