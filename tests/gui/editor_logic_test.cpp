// The editor's logic without a window: the watcher's debounce and content hash (and the watcher
// itself on a temporary directory, inotify and polling), log parsing, dirty title, recent list,
// and that the mouse camera stays inside the documented ranges.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <stdexcept>
#include <thread>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/limits.h"
#include "platform/file_watcher.h"
#include "io/preset_io.h"
#include "ui/editor_state.h"
#include "ui/structure_job.h"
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
    const fs::path file = dir / "a.glsl", other = dir / "b.glsl", sentinel = dir / "c.glsl";
    writeFile(file, "one");
    writeFile(other, "x");
    writeFile(sentinel, "s0");
    plab::FileWatcherOptions options;
    options.forcePolling = GetParam();
    plab::FileWatcher w({file.string(), sentinel.string()}, nullptr, options);
    EXPECT_EQ(w.polling(), GetParam());
    ASSERT_TRUE(w.waitForBaseline(10s)) << "the watcher thread never took its baseline";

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
    // Then a real change to another watched file. Its event comes after theirs (one queue, one
    // thread, earlier debounce deadlines first), so once it is reported they have been weighed
    // and dropped: waiting for it waits for their outcome, where a quiet spell would only guess.
    writeFile(sentinel, "s1");
    changes = waitForChanges(w, 5s);
    ASSERT_EQ(changes.size(), 1u);
    EXPECT_EQ(fs::path(changes[0].path), fs::absolute(sentinel).lexically_normal());

    // A new file set (what the editor gives it when an #include changes): its baseline is taken
    // once, and writes after it are changes. (inotify: removing the old watches queues an
    // IN_IGNORED for each, which once made the watcher take its baseline again and again,
    // absorbing writes into it.)
    w.setFiles({file.string(), sentinel.string()});
    ASSERT_TRUE(w.waitForBaseline(10s));
    for (int round = 0; round < 3; ++round) {
        writeFile(file, "after setFiles " + std::to_string(round));
        changes = waitForChanges(w, 5s);
        ASSERT_EQ(changes.size(), 1u) << "round " << round;
        EXPECT_EQ(fs::path(changes[0].path), fs::absolute(file).lexically_normal());
    }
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

// Undo for the whole document (ui/document_history.h). Each observe() is a frame; a change becomes
// a step once nothing is held and the document is the same as at the frame before.
namespace {
void frames(plab::ui::DocumentHistory& h, const plab::Preset& doc, bool held, int n = 2) {
    for (int i = 0; i < n; ++i) h.observe(doc, held);
}
}  // namespace

TEST(DocumentHistory, EveryChangeIsAStepUndoneNewestFirstAndRedone) {
    plab::ui::DocumentHistory h;
    plab::Preset doc;
    const plab::Preset original = doc;
    h.reset(doc);
    EXPECT_FALSE(h.undo(doc)) << "nothing to undo";
    doc.technique.kind = plab::TechniqueKind::Relief;  // the technique control
    frames(h, doc, false);
    doc.light->intensity = 2.5f;  // the light
    frames(h, doc, false);
    doc.effects = {"lighting", "self_shadow"};  // the effects
    frames(h, doc, false);
    doc.heightMap.generator.width = 128;  // the height map
    frames(h, doc, false);
    EXPECT_EQ(h.undoSteps(), 4u);

    auto back = h.undo(doc);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->heightMap.generator.width, original.heightMap.generator.width);
    EXPECT_EQ(back->effects, (std::vector<std::string>{"lighting", "self_shadow"}));
    doc = *back;
    for (int k = 0; k < 3; ++k) doc = *h.undo(doc);
    EXPECT_EQ(plab::presetToJson(doc, ""), plab::presetToJson(original, ""));
    EXPECT_FALSE(h.undo(doc));
    for (int k = 0; k < 4; ++k) doc = *h.redo(doc);
    EXPECT_EQ(doc.technique.kind, plab::TechniqueKind::Relief);
    EXPECT_FLOAT_EQ(doc.light->intensity, 2.5f);
    EXPECT_FALSE(h.redo(doc));
    // A new edit after an undo drops what could be redone.
    doc = *h.undo(doc);
    doc.camera.azimuthDeg = 12.0f;
    frames(h, doc, false);
    EXPECT_FALSE(h.canRedo());
}

TEST(DocumentHistory, ASliderDragOrAnOrbitHeldOverManyFramesIsOneStep) {
    plab::ui::DocumentHistory h;
    plab::Preset doc;
    const float before = doc.camera.azimuthDeg;
    h.reset(doc);
    for (int i = 1; i <= 30; ++i) {  // an orbit: the camera moves every frame while the button is down
        doc.camera.azimuthDeg = before + float(i);
        h.observe(doc, true);
    }
    EXPECT_EQ(h.undoSteps(), 0u) << "nothing is a step while the drag is held";
    frames(h, doc, false);
    EXPECT_EQ(h.undoSteps(), 1u);
    // A wheel zoom changes the document on consecutive frames with nothing held: one step too,
    // committed once it stops changing.
    for (int i = 1; i <= 5; ++i) {
        doc.camera.distance += 0.1f;
        h.observe(doc, false);
    }
    h.observe(doc, false);
    EXPECT_EQ(h.undoSteps(), 2u);
    doc = *h.undo(doc);
    doc = *h.undo(doc);
    EXPECT_FLOAT_EQ(doc.camera.azimuthDeg, before);
}

TEST(DocumentHistory, AChangeStillHeldIsUndoneAsAStepOfItsOwn) {
    plab::ui::DocumentHistory h;
    plab::Preset doc;
    h.reset(doc);
    doc.technique.heightScale = 0.2f;
    h.observe(doc, true);  // Ctrl+Z while the slider is still held
    const auto back = h.undo(doc);
    ASSERT_TRUE(back);
    EXPECT_FLOAT_EQ(back->technique.heightScale, plab::Preset().technique.heightScale);
    const auto again = h.redo(*back);
    ASSERT_TRUE(again);
    EXPECT_FLOAT_EQ(again->technique.heightScale, 0.2f);
}

// An edit after an undo abandons what could be redone, also when Ctrl+Z comes while it is still
// held: redo then gives that edit back, and nothing from the abandoned branch.
TEST(DocumentHistory, AnEditHeldAfterAnUndoDropsTheAbandonedRedo) {
    plab::ui::DocumentHistory h;
    plab::Preset doc;
    h.reset(doc);
    doc.camera.azimuthDeg = 10.0f;  // B
    frames(h, doc, false);
    doc = *h.undo(doc);  // back to A; B could be redone
    doc.camera.elevationDeg = 33.0f;  // C, still held
    h.observe(doc, true);
    doc = *h.undo(doc);  // back to A; only C can be redone
    doc = *h.redo(doc);
    EXPECT_FLOAT_EQ(doc.camera.elevationDeg, 33.0f);
    EXPECT_FLOAT_EQ(doc.camera.azimuthDeg, plab::Preset().camera.azimuthDeg);
    EXPECT_FALSE(h.redo(doc)) << "B was abandoned by C";
}

TEST(DocumentHistory, IsBounded) {
    plab::ui::DocumentHistory h;
    plab::Preset doc;
    h.reset(doc);
    for (size_t k = 0; k < plab::ui::kUndoSteps + 20; ++k) {
        doc.camera.azimuthDeg = float(k % 300);
        frames(h, doc, false);
    }
    EXPECT_EQ(h.undoSteps(), plab::ui::kUndoSteps);
}

// Undoing back to the saved document makes it the saved text again: the host's dirty mark (the
// preset's JSON against the saved JSON) clears.
TEST(DocumentHistory, UndoingBackToTheSavedStateClearsTheDirtyMark) {
    plab::ui::EditorState s;
    s.savedJson = plab::presetToJson(s.preset, s.presetPath);
    s.history.reset(s.preset);
    s.preset.mesh.kind = plab::MeshKind::Sphere;
    frames(s.history, s.preset, false);
    EXPECT_NE(plab::presetToJson(s.preset, s.presetPath), s.savedJson);
    plab::ui::Changes c;
    ASSERT_TRUE(plab::ui::undoLast(s, &c));
    EXPECT_TRUE(c.scene) << "a mesh change is a scene change for the renderer";
    EXPECT_FALSE(c.maps);
    EXPECT_EQ(plab::presetToJson(s.preset, s.presetPath), s.savedJson);
}

TEST(DocumentHistory, ChangesBetweenSaysWhatTheRendererRedoes) {
    plab::Preset a;
    plab::Preset b = a;
    b.technique.maxSteps = 7;
    b.camera.elevationDeg = 20.0f;
    auto c = plab::ui::changesBetween(a, b);
    EXPECT_TRUE(c.view);
    EXPECT_FALSE(c.scene);
    EXPECT_FALSE(c.maps);
    b = a;
    b.heightMap.generator.width = 64;
    c = plab::ui::changesBetween(a, b);
    EXPECT_TRUE(c.maps);
    b = a;
    b.wrap = plab::Wrap::Clamp;
    c = plab::ui::changesBetween(a, b);
    EXPECT_TRUE(c.scene);
    EXPECT_FALSE(c.maps);
}

// The accuracy panel's "cheapest" button is one named step: undo restores the technique before it.
TEST(EditorState, TheCheapestButtonIsOneNamedStepOfTheHistory) {
    plab::ui::EditorState s;
    s.preset.technique.kind = plab::TechniqueKind::Pom;
    s.history.reset(s.preset);
    const plab::TechniqueSettings original = s.preset.technique;
    EXPECT_FALSE(plab::ui::undoLast(s));
    plab::TechniqueSettings maxmip = original;
    maxmip.kind = plab::TechniqueKind::Maxmip;
    maxmip.maxmipSteps = 64;
    plab::ui::applyTechniqueUndoably(s, maxmip, "cheapest: maxmip");
    EXPECT_EQ(s.history.undoLabel(s.preset), "cheapest: maxmip");
    EXPECT_EQ(s.preset.technique, maxmip);
    EXPECT_TRUE(plab::ui::undoLast(s));
    EXPECT_EQ(s.preset.technique, original);
    EXPECT_TRUE(plab::ui::redoLast(s));
    EXPECT_EQ(s.preset.technique, maxmip);
}

// The editor's structure worker (ui/structure_job.h): it completes and then reports the key built,
// a new request drops the old result (the dropped worker still ends and is joined), a failure is
// reported once and not retried. Work functions here wait on flags the test sets, so no outcome
// depends on timing; waits are bounded only so a broken job fails instead of hanging.
namespace job {
using plab::ui::StructureJob;
using plab::ui::StructureKey;

StructureKey key(uint64_t hash) {
    StructureKey k;
    k.mapHash = hash;
    k.width = k.height = 4;
    k.needs = 2;  // any non-zero structure bit
    return k;
}

StructureJob::Poll pollUntilDone(StructureJob& j) {
    for (int k = 0; k < 20000; ++k) {
        const StructureJob::Poll p = j.poll();
        if (p != StructureJob::Poll::Running) return p;
        std::this_thread::sleep_for(1ms);
    }
    return StructureJob::Poll::Running;
}
}  // namespace job

TEST(StructureJob, CompletesThenReportsTheKeyBuilt) {
    std::atomic<int> builds{0}, wakeups{0};
    std::atomic<bool> release{false};
    job::StructureJob j([&] { ++wakeups; }, [&](const plab::TechniqueSettings&, const plab::HeightMap&, plab::Wrap, const plab::WorkControl&) {
        while (!release) std::this_thread::yield();
        ++builds;
    });
    const plab::HeightMap map(4, 4, std::vector<float>(16, 0.5f));
    const plab::TechniqueSettings settings{};
    EXPECT_FALSE(j.ready(job::key(1), settings, map, plab::Wrap::Repeat));  // started
    EXPECT_TRUE(j.running());
    EXPECT_FALSE(j.ready(job::key(1), settings, map, plab::Wrap::Repeat));  // on its way: no second worker
    EXPECT_EQ(j.poll(), job::StructureJob::Poll::Running);
    release = true;
    EXPECT_EQ(job::pollUntilDone(j), job::StructureJob::Poll::Finished);
    EXPECT_EQ(j.poll(), job::StructureJob::Poll::Idle);  // Finished is reported once
    EXPECT_TRUE(j.ready(job::key(1), settings, map, plab::Wrap::Repeat));
    EXPECT_FALSE(j.running());
    EXPECT_EQ(builds, 1);
    EXPECT_EQ(wakeups, 1);
    plab::ui::StructureKey none;  // a technique without structures is always ready
    EXPECT_TRUE(j.ready(none, settings, map, plab::Wrap::Repeat));
}

TEST(StructureJob, ANewRequestDropsTheOldResult) {
    std::atomic<bool> release{false};
    std::atomic<int> builds{0};
    job::StructureJob j({}, [&](const plab::TechniqueSettings&, const plab::HeightMap&, plab::Wrap, const plab::WorkControl&) {
        while (!release) std::this_thread::yield();
        ++builds;
    });
    const plab::HeightMap map(4, 4, std::vector<float>(16, 0.5f));
    EXPECT_FALSE(j.ready(job::key(1), {}, map, plab::Wrap::Repeat));
    EXPECT_FALSE(j.ready(job::key(2), {}, map, plab::Wrap::Repeat));  // the scene changed again
    EXPECT_EQ(j.droppedWorkers(), 1u);
    ASSERT_TRUE(j.building());
    EXPECT_EQ(j.building()->mapHash, 2u);
    release = true;
    EXPECT_EQ(job::pollUntilDone(j), job::StructureJob::Poll::Finished);
    for (int k = 0; k < 20000 && j.droppedWorkers() > 0; ++k) {  // the dropped one ends and is joined
        j.poll();
        std::this_thread::sleep_for(1ms);
    }
    EXPECT_EQ(j.droppedWorkers(), 0u);
    EXPECT_EQ(builds, 2);
    EXPECT_TRUE(j.ready(job::key(2), {}, map, plab::Wrap::Repeat));
    EXPECT_FALSE(j.ready(job::key(1), {}, map, plab::Wrap::Repeat));  // its result was dropped: built again
    EXPECT_TRUE(j.running());
}

TEST(StructureJob, AFailureIsReportedOnceAndNotRetried) {
    std::atomic<int> builds{0};
    job::StructureJob j({}, [&](const plab::TechniqueSettings&, const plab::HeightMap&, plab::Wrap, const plab::WorkControl&) {
        ++builds;
        throw std::runtime_error("too large");
    });
    const plab::HeightMap map(4, 4, std::vector<float>(16, 0.5f));
    const plab::TechniqueSettings settings{};
    EXPECT_FALSE(j.ready(job::key(7), settings, map, plab::Wrap::Repeat));
    EXPECT_EQ(job::pollUntilDone(j), job::StructureJob::Poll::Failed);
    EXPECT_NE(j.error().find("too large"), std::string::npos);
    EXPECT_FALSE(j.ready(job::key(7), settings, map, plab::Wrap::Repeat));
    EXPECT_FALSE(j.running());
    EXPECT_EQ(builds, 1);
}

TEST(StructureJob, TheDefaultWorkBuildsWhatTheTechniqueReads) {
    plab::TechniqueSettings maxmip;
    maxmip.kind = plab::TechniqueKind::Maxmip;
    std::vector<float> texels(64 * 64);
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = float(i % 7) / 7.0f;
    const plab::HeightMap map(64, 64, texels);
    const plab::ui::StructureKey k = plab::ui::structureKey(maxmip, map, map.contentHash(), plab::Wrap::Repeat, true);
    EXPECT_NE(k.needs, 0);
    EXPECT_EQ(plab::ui::structureName(maxmip), "max pyramid");
    job::StructureJob j;
    EXPECT_FALSE(j.ready(k, maxmip, map, plab::Wrap::Repeat));
    EXPECT_EQ(job::pollUntilDone(j), job::StructureJob::Poll::Finished);
    EXPECT_TRUE(j.ready(k, maxmip, map, plab::Wrap::Repeat));
    plab::TechniqueSettings pom;
    pom.kind = plab::TechniqueKind::Pom;
    EXPECT_EQ(plab::ui::structureKey(pom, map, map.contentHash(), plab::Wrap::Repeat, true).needs, 0);
}
