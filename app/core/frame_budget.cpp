// ResolutionGovernor (core/frame_budget.h).
#include "core/frame_budget.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace plab {

namespace {
// Weight of the newest frame in the smoothed times: one slow frame (a page fault, another process)
// moves the scale by at most a step or two, a scene that became heavier is followed within frames.
constexpr double kNewWeight = 0.5;

double smooth(double old, double now) { return old < 0.0 ? now : old + kNewWeight * (now - old); }
}  // namespace

void ResolutionGovernor::setBudgetMs(double budgetMs) {
    mBudgetMs = kFrameBudgetRange.clamp(budgetMs, kDefaultFrameBudgetMs);
    choose();
}

void ResolutionGovernor::reset() {
    mFullSceneMs = -1.0;
    mOtherMs = 0.0;
    mScale = 1.0f;
}

void ResolutionGovernor::noteFrame(float scale, double sceneMs, double frameMs) {
    if (!(scale > 0.0f) || !std::isfinite(sceneMs) || !std::isfinite(frameMs) || sceneMs < 0.0) return;
    const double area = double(scale) * double(scale);
    mFullSceneMs = smooth(mFullSceneMs, sceneMs / area);
    mOtherMs = std::max(0.0, mOtherMs + kNewWeight * (std::max(0.0, frameMs - sceneMs) - mOtherMs));
    choose();
}

void ResolutionGovernor::choose() {
    if (mFullSceneMs < 0.0) {
        mScale = 1.0f;
        return;
    }
    // What the scene may take: the budget less the part of the frame that does not scale, but never
    // less than a quarter of the budget (panels that alone overrun it still leave the scene some).
    const double sceneBudget = std::max(mBudgetMs - mOtherMs, 0.25 * mBudgetMs);
    if (mFullSceneMs <= sceneBudget) {
        mScale = 1.0f;
        return;
    }
    const double fit = std::sqrt(sceneBudget / mFullSceneMs);  // area ~ time
    const double steps = std::floor(fit / double(kResolutionScaleStep) + 1e-6);  // 0.5 / 0.05f is 9.99...
    mScale = std::clamp(float(steps) * kResolutionScaleStep, kMinResolutionScale, 1.0f);
}

glm::ivec2 scaledSize(glm::ivec2 fullSize, float scale) {
    const float s = std::isfinite(scale) ? std::clamp(scale, kMinResolutionScale, 1.0f) : 1.0f;
    return glm::max(glm::ivec2(glm::round(glm::vec2(fullSize) * s)), glm::ivec2(1));
}

}  // namespace plab
