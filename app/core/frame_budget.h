// The editor's resolution while interacting: the linear scale (both axes) at which the viewport is
// rendered while the camera, a control or the shaders change, chosen from measured frame times so
// that a frame stays within a budget; once nothing has changed for the settle time the caller
// renders at full resolution. Pure (std only): the caller measures (glFinish + steady clock) and
// reports; this only does the arithmetic, so it is tested without a clock or a context.
#pragma once

#include <glm/vec2.hpp>

#include "core/limits.h"

namespace plab {

inline constexpr double kDefaultFrameBudgetMs = 33.0;  // ~30 frames a second
inline constexpr double kDefaultSettleMs = 150.0;  // no change for this long: full resolution
inline constexpr float kMinResolutionScale = 0.2f;  // a 1280x720 viewport no coarser than 256x144
inline constexpr float kResolutionScaleStep = 0.05f;  // scales are multiples of this (fewer resizes)

class ResolutionGovernor {
public:
    explicit ResolutionGovernor(double budgetMs = kDefaultFrameBudgetMs) { setBudgetMs(budgetMs); }

    // Clamped to kFrameBudgetRange (core/limits.h); non-finite: the default.
    void setBudgetMs(double budgetMs);
    double budgetMs() const { return mBudgetMs; }

    // One drawn frame: the scale it was rendered at, the scene's own time (draw + glFinish) and the
    // whole frame's (panels, blit, swap included). Frames of any scale refine the estimate of the
    // scene's cost per full-resolution frame (its time over scale^2: fill-bound).
    void noteFrame(float scale, double sceneMs, double frameMs);

    // The scale for the next frame while interacting: 1 when a full-resolution frame fits the budget
    // (or nothing was measured yet), else the largest multiple of kResolutionScaleStep whose
    // predicted frame fits, at least kMinResolutionScale.
    float interactiveScale() const { return mScale; }

    // Whether a frame was measured since construction or reset().
    bool measured() const { return mFullSceneMs >= 0.0; }
    double predictedFullSceneMs() const { return mFullSceneMs; }
    // A new scene or program: what was learnt about the old one does not apply.
    void reset();

private:
    void choose();
    double mBudgetMs = kDefaultFrameBudgetMs;
    double mFullSceneMs = -1.0;  // smoothed scene time at scale 1
    double mOtherMs = 0.0;       // smoothed rest of the frame (does not scale)
    float mScale = 1.0f;
};

// The render size at `scale` of a viewport (each axis rounded, at least 1 pixel).
glm::ivec2 scaledSize(glm::ivec2 fullSize, float scale);

}  // namespace plab
