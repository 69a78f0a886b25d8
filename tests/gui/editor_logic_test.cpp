// The editor's logic without a window: the watcher's debounce and content hash (and the watcher
// itself on a temporary directory, inotify and polling), log parsing, dirty title, recent list,
// and that the mouse camera stays inside the documented ranges.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/limits.h"
#include "platform/file_watcher.h"
#include "ui/editor_state.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using plab::SteadyTime;

TEST(Debouncer, WaitsForQuietThenReportsOnceWithTheFirstEventTime) {
    plab::Debouncer d(30ms, 250ms);
    const SteadyTime t0{};
    d.touch("a", t0);
    d.touch("a", t0 + 20ms);
    EXPECT_TRUE(d.takeDue(t0 + 40ms).empty());  // 20 ms since the last event
    ASSERT_TRUE(d.nextDeadline());
    EXPECT_EQ(*d.nextDeadline(), t0 + 50ms);
    const auto due = d.takeDue(t0 + 50ms);
    ASSERT_EQ(due.size(), 1u);
    EXPECT_EQ(due[0].first, "a");
    EXPECT_EQ(due[0].second, t0);
    EXPECT_TRUE(d.empty());
    EXPECT_TRUE(d.takeDue(t0 + 1s).empty());
}

TEST(Debouncer, ABurstThatNeverGoesQuietIsReportedAtMaxWait) {
    plab::Debouncer d(30ms, 250ms);
    const SteadyTime t0{};
    for (int i = 0; i < 30; ++i) {
        d.touch("a", t0 + i * 10ms);
        const auto due = d.takeDue(t0 + i * 10ms);
        if (i * 10 < 250) {
            EXPECT_TRUE(due.empty()) << i;
        } else {
            ASSERT_EQ(due.size(), 1u) << i;
            return;
        }
    }
    FAIL() << "never reported";
}

TEST(Debouncer, PathsAreIndependent) {
    plab::Debouncer d(30ms, 250ms);
    const SteadyTime t0{};
    d.touch("a", t0);
    d.touch("b", t0 + 25ms);
    auto due = d.takeDue(t0 + 30ms);
    ASSERT_EQ(due.size(), 1u);
    EXPECT_EQ(due[0].first, "a");
    due = d.takeDue(t0 + 55ms);
    ASSERT_EQ(due.size(), 1u);
    EXPECT_EQ(due[0].first, "b");
}

TEST(FileHash, DistinguishesContentNotTime) {
    EXPECT_EQ(plab::hashBytes("abc"), plab::hashBytes("abc"));
    EXPECT_NE(plab::hashBytes("abc"), plab::hashBytes("abd"));
    EXPECT_EQ(plab::hashBytes(""), 14695981039346656037ull);  // FNV-1a offset basis
    EXPECT_FALSE(plab::hashFile("/nonexistent/plab/file"));
}

fs::path scratch(const std::string& name) { return plab::test::scratchDir("gui", name); }

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// Waits (bounded) until the watcher reports something; returns what it reported.
std::vector<plab::FileChange> waitForChanges(plab::FileWatcher& w, std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    for (;;) {
        auto changes = w.takeChanges();
        if (!changes.empty() || std::chrono::steady_clock::now() > end) return changes;
        std::this_thread::sleep_for(5ms);
    }
}

class Watcher : public ::testing::TestWithParam<bool> {};  // param: force polling

TEST_P(Watcher, SeesInPlaceWritesAndRenamesIgnoresIdenticalRewrites) {
    const fs::path dir = scratch(GetParam() ? "watch_poll" : "watch_inotify");
    const fs::path file = dir / "a.glsl", other = dir / "b.glsl";
    writeFile(file, "one");
    writeFile(other, "x");
    plab::FileWatcherOptions options;
    options.forcePolling = GetParam();
    plab::FileWatcher w({file.string()}, nullptr, options);
    EXPECT_EQ(w.polling(), GetParam());
    std::this_thread::sleep_for(200ms);  // let it take its baseline

    writeFile(file, "two");  // in place
    auto changes = waitForChanges(w, 5s);
    ASSERT_EQ(changes.size(), 1u);
    EXPECT_EQ(fs::path(changes[0].path), fs::absolute(file).lexically_normal());
    EXPECT_LE(changes[0].firstEvent, changes[0].confirmed);

    writeFile(dir / "a.glsl.tmp", "three");  // write a temporary file, rename it over
    fs::rename(dir / "a.glsl.tmp", file);
    changes = waitForChanges(w, 5s);
    ASSERT_EQ(changes.size(), 1u);

    writeFile(file, "three");  // same content: not a change
    writeFile(other, "y");     // not watched
    changes = waitForChanges(w, 600ms);
    EXPECT_TRUE(changes.empty());
}

INSTANTIATE_TEST_SUITE_P(Gui, Watcher, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "Polling" : "Inotify"; });

TEST(EditorLog, FormatsAMessageAsFileLineSeverityText) {
    EXPECT_EQ(plab::ui::formatLogMessage({"techniques/march.glsl", 41, "error", "syntax error"}),
              "techniques/march.glsl:41: error: syntax error");
    EXPECT_EQ(plab::ui::formatLogMessage({"", 0, "warning", "no file"}), "warning: no file");
}

TEST(EditorState, TitleMarksUnsavedChanges) {
    plab::ui::EditorState s;
    s.presetPath = "/x/y/default.json";
    EXPECT_EQ(plab::ui::windowTitle(s), "plab - default.json");
    s.dirty = true;
    EXPECT_EQ(plab::ui::windowTitle(s), "plab - default.json*");
    s.presetPath.clear();
    EXPECT_EQ(plab::ui::windowTitle(s), "plab - untitled*");
}

TEST(EditorState, RecentListIsMostRecentFirstWithoutDuplicates) {
    std::vector<std::string> recent;
    for (const char* p : {"a", "b", "c", "a"}) plab::ui::pushRecent(recent, p, 3);
    EXPECT_EQ(recent, (std::vector<std::string>{"a", "c", "b"}));
    plab::ui::pushRecent(recent, "d", 3);
    EXPECT_EQ(recent, (std::vector<std::string>{"d", "a", "c"}));
}

TEST(EditorCamera, MouseNeverLeavesTheDocumentedRanges) {
    plab::Camera c;
    for (int i = 0; i < 50; ++i) plab::ui::orbitCamera(c, {1234.0f, 987.0f}, {800, 600});
    EXPECT_TRUE(plab::kAzimuthRange.contains(c.azimuthDeg));
    EXPECT_EQ(c.elevationDeg, float(plab::kElevationRange.max));
    for (int i = 0; i < 50; ++i) plab::ui::orbitCamera(c, {-4321.0f, -987.0f}, {800, 600});
    EXPECT_TRUE(plab::kAzimuthRange.contains(c.azimuthDeg));
    EXPECT_EQ(c.elevationDeg, float(plab::kElevationRange.min));
    for (int i = 0; i < 500; ++i) plab::ui::zoomCamera(c, 5.0f);
    EXPECT_EQ(c.distance, float(plab::kDistanceRange.min));
    for (int i = 0; i < 500; ++i) plab::ui::zoomCamera(c, -5.0f);
    EXPECT_EQ(c.distance, float(plab::kDistanceRange.max));
}

TEST(EditorCamera, OrbitAcrossTheViewportTurnsOnceAndPanMovesTheTarget) {
    plab::Camera c;
    c.azimuthDeg = 10.0f;
    plab::ui::orbitCamera(c, {800.0f, 0.0f}, {800, 600});  // full width = 360 degrees
    EXPECT_NEAR(c.azimuthDeg, 10.0f, 1e-3f);
    c.elevationDeg = 0.0f;
    plab::ui::orbitCamera(c, {0.0f, 150.0f}, {800, 600});  // a quarter of the height = 45 degrees
    EXPECT_NEAR(c.elevationDeg, 45.0f, 1e-3f);
    const glm::vec3 before = c.target;
    plab::ui::panCamera(c, {100.0f, 0.0f}, {800, 600});
    EXPECT_GT(glm::length(c.target - before), 0.01f);
    EXPECT_NEAR(c.target.z, before.z, 1e-4f);  // a sideways drag moves along the horizontal right vector
}

TEST(EditorState, ViewPresetRendersAtTheViewportSize) {
    plab::ui::EditorState s;
    s.preset.renderSize = {320, 320};
    s.viewportSize = {940, 701};
    EXPECT_EQ(plab::ui::viewPreset(s).renderSize, glm::ivec2(940, 701));
    EXPECT_EQ(s.preset.renderSize, glm::ivec2(320, 320));  // the document keeps its own size
}

}  // namespace
