// The editor's interactive resolution (core/frame_budget.h): full resolution while a frame fits the
// budget, a scale whose predicted frame fits when it does not, in steps, bounded, and the size it
// gives. Times are made-up inputs, not measurements.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/frame_budget.h"

namespace plab {
namespace {

struct ScaleCase {
    const char* name;
    double budgetMs;
    double fullSceneMs;  // reported for a full-resolution frame, several times (steady state)
    double otherMs;      // the rest of the frame
    float expected;
};

// Predicted scene time at scale s: fullSceneMs * s^2; the scene's share is budget - other.
const ScaleCase kScaleCases[] = {
    {"fits", 33.0, 20.0, 5.0, 1.0f},
    {"just fits", 33.0, 28.0, 5.0, 1.0f},
    {"four times over: half", 33.0, 4 * 28.0, 5.0, 0.5f},             // sqrt(28/112) = 0.5
    {"heavy maxmip", 33.0, 222.0, 5.0, 0.35f},                          // sqrt(28/222) = 0.355
    {"panels alone over budget", 33.0, 100.0, 40.0, 0.25f},             // quarter budget: sqrt(8.25/100)
    {"hopeless: the floor", 33.0, 1e6, 5.0, kMinResolutionScale},
    {"a larger budget", 100.0, 222.0, 5.0, 0.65f},                      // sqrt(95/222) = 0.654
};

TEST(ResolutionGovernor, ChoosesTheLargestStepThatFits) {
    for (const ScaleCase& c : kScaleCases) {
        SCOPED_TRACE(c.name);
        ResolutionGovernor g(c.budgetMs);
        EXPECT_EQ(g.interactiveScale(), 1.0f);  // nothing measured: full resolution
        for (int k = 0; k < 20; ++k) g.noteFrame(1.0f, c.fullSceneMs, c.fullSceneMs + c.otherMs);
        EXPECT_NEAR(g.interactiveScale(), c.expected, 1e-6f);
        const float s = g.interactiveScale();
        if (s < 1.0f && s > kMinResolutionScale) {  // the next step up would not have fitted
            const double next = double(s + kResolutionScaleStep);
            EXPECT_GT(c.fullSceneMs * next * next, std::max(c.budgetMs - c.otherMs, 0.25 * c.budgetMs));
        }
    }
}

TEST(ResolutionGovernor, LearnsFromReducedFramesAndForgetsOnReset) {
    ResolutionGovernor g(33.0);
    // Frames at half resolution taking 50 ms: a full one would take 200 ms.
    for (int k = 0; k < 20; ++k) g.noteFrame(0.5f, 50.0, 50.0);
    EXPECT_NEAR(g.predictedFullSceneMs(), 200.0, 1e-6);
    EXPECT_NEAR(g.interactiveScale(), 0.40f, 1e-6f);  // sqrt(33/200) = 0.406
    // The scene got light (another technique): the scale climbs back to 1.
    for (int k = 0; k < 20; ++k) g.noteFrame(g.interactiveScale(), 1.0, 2.0);
    EXPECT_EQ(g.interactiveScale(), 1.0f);
    g.noteFrame(1.0f, 500.0, 500.0);
    EXPECT_LT(g.interactiveScale(), 1.0f);
    g.reset();
    EXPECT_FALSE(g.measured());
    EXPECT_EQ(g.interactiveScale(), 1.0f);
}

TEST(ResolutionGovernor, IgnoresUnusableInputAndClampsTheBudget) {
    ResolutionGovernor g(33.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    g.noteFrame(1.0f, nan, 10.0);
    g.noteFrame(0.0f, 10.0, 10.0);
    g.noteFrame(1.0f, -1.0, 10.0);
    EXPECT_FALSE(g.measured());
    g.setBudgetMs(0.0);
    EXPECT_EQ(g.budgetMs(), kFrameBudgetRange.min);
    g.setBudgetMs(1e9);
    EXPECT_EQ(g.budgetMs(), kFrameBudgetRange.max);
    g.setBudgetMs(nan);
    EXPECT_EQ(g.budgetMs(), kDefaultFrameBudgetMs);
}

TEST(ResolutionGovernor, ScaledSizeRoundsAndStaysPositive) {
    EXPECT_EQ(scaledSize({1280, 720}, 1.0f), glm::ivec2(1280, 720));
    EXPECT_EQ(scaledSize({1280, 720}, 0.5f), glm::ivec2(640, 360));
    EXPECT_EQ(scaledSize({1280, 720}, 0.35f), glm::ivec2(448, 252));
    EXPECT_EQ(scaledSize({1280, 720}, 0.0f), scaledSize({1280, 720}, kMinResolutionScale));  // clamped
    EXPECT_EQ(scaledSize({1, 1}, 0.2f), glm::ivec2(1, 1));
    EXPECT_EQ(scaledSize({1280, 720}, std::numeric_limits<float>::quiet_NaN()), glm::ivec2(1280, 720));
}

}  // namespace
}  // namespace plab
