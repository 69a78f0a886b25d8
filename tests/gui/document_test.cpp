// The editor's document part (app/editor/document.h) without a window or GL: a host that records
// what the renderer would be asked. Opening, saving and the dirty mark, the controls' changes as
// uploads, a map that does not load, undo through the history, and the fallback drawn while a
// technique's structure builds.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "editor/document.h"
#include "io/preset_io.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::Preset;
using plab::TechniqueKind;

struct RecordingHost : plab::editor::DocumentHost {
    plab::ui::EditorState s;
    std::vector<TechniqueKind> scenes, views;  // the technique of each upload
    int sceneChanges = 0, redraws = 0, failures = 0;
    std::string title;
    std::vector<std::string> lines;

    plab::ui::EditorState& state() override { return s; }
    void uploadScene(const Preset& view, const plab::HeightMap&, const plab::Image&, const plab::Image&) override {
        scenes.push_back(view.technique.kind);
    }
    void uploadView(const Preset& view) override { views.push_back(view.technique.kind); }
    TechniqueKind drawnTechnique() const override { return views.empty() ? TechniqueKind::Pom : views.back(); }
    void sceneChanged() override { ++sceneChanges; }
    void buildFailed(const std::exception&) override { ++failures; }
    void redraw() override { ++redraws; }
    void titleChanged(const std::string& t) override { title = t; }
    void logLine(const std::string& line) override { lines.push_back(line); }
};

TEST(Document, OpensSavesAndKeepsTheDirtyMarkAndTitle) {
    const fs::path dir = plab::test::scratchDir("gui", "document_open_save");
    RecordingHost host;
    plab::editor::Document doc(host);
    ASSERT_TRUE(doc.open(plab::test::presetPath("default.json"))) << host.s.statusLine;
    EXPECT_EQ(host.scenes.size(), 1u);
    EXPECT_EQ(host.sceneChanges, 1);
    EXPECT_FALSE(host.s.dirty);
    EXPECT_EQ(host.title, "plab - default.json");
    EXPECT_EQ(host.s.recent.front(), plab::test::presetPath("default.json"));

    const uint64_t version = doc.version();
    host.s.preset.technique.heightScale = 0.03f;
    plab::ui::Changes view;
    view.view = true;
    doc.applyChanges(view);
    EXPECT_EQ(host.views.size(), 1u) << "a view change sets the view, uploads nothing";
    EXPECT_EQ(host.scenes.size(), 1u);
    EXPECT_GT(doc.version(), version);
    EXPECT_TRUE(host.s.dirty);
    EXPECT_EQ(host.title, "plab - default.json*");

    const std::string saved = (dir / "saved.json").string();
    ASSERT_TRUE(doc.save(saved)) << host.s.statusLine;
    EXPECT_FALSE(host.s.dirty);
    EXPECT_EQ(host.s.presetPath, saved);
    EXPECT_EQ(host.title, "plab - saved.json");
    EXPECT_EQ(host.s.recent.front(), saved);
    EXPECT_EQ(plab::presetToJson(plab::loadPreset(saved), saved), host.s.savedJson);

    // One that cannot be read: the document stays as it was.
    EXPECT_FALSE(doc.open((dir / "missing.json").string()));
    EXPECT_EQ(host.s.presetPath, saved);
    EXPECT_NE(host.s.statusLine.find("cannot open:"), std::string::npos) << host.s.statusLine;
    EXPECT_FALSE(doc.save((dir / "no such folder" / "x.json").string()));
    EXPECT_NE(host.s.statusLine.find("not saved:"), std::string::npos) << host.s.statusLine;
}

TEST(Document, AMapThatDoesNotLoadKeepsTheMapsDrawn) {
    RecordingHost host;
    plab::editor::Document doc(host);
    ASSERT_TRUE(doc.open(plab::test::presetPath("default.json")));
    const std::string before = plab::presetToJson(host.s.preset, host.s.presetPath);
    const uint64_t hash = doc.heightMap().contentHash();
    host.s.preset.heightMap.file = "/nonexistent/height.png";
    plab::ui::Changes maps;
    maps.maps = true;
    doc.applyChanges(maps);
    EXPECT_NE(host.s.statusLine.find("maps:"), std::string::npos) << host.s.statusLine;
    EXPECT_EQ(plab::presetToJson(host.s.preset, host.s.presetPath), before) << "the document's maps restored";
    EXPECT_EQ(doc.heightMap().contentHash(), hash);
    EXPECT_EQ(host.scenes.size(), 1u) << "nothing uploaded";
}

TEST(Document, UndoGoesBackThroughTheHistoryToTheSavedState) {
    RecordingHost host;
    plab::editor::Document doc(host);
    ASSERT_TRUE(doc.open(plab::test::presetPath("default.json")));
    EXPECT_FALSE(doc.undo()) << "nothing to undo in a new document";
    host.s.preset.mesh.kind = plab::MeshKind::Sphere;
    plab::ui::Changes scene;
    scene.scene = true;
    doc.applyChanges(scene);
    EXPECT_EQ(host.scenes.size(), 2u);
    doc.observe(false);
    doc.observe(false);  // the same as the frame before: a step
    EXPECT_TRUE(host.s.dirty);
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(host.s.preset.mesh.kind, plab::MeshKind::Plane);
    EXPECT_EQ(host.scenes.size(), 3u) << "undoing a mesh change uploads the scene";
    EXPECT_FALSE(host.s.dirty);
    EXPECT_EQ(host.s.statusLine, "undone");
}

TEST(Document, ATechniqueWhoseStructureBuildsDrawsAFallbackUntilItIsReady) {
    RecordingHost host;
    plab::editor::Document doc(host);
    ASSERT_TRUE(doc.open(plab::test::presetPath("default.json")));
    host.s.preset.technique.kind = TechniqueKind::Cone;
    plab::ui::Changes view;
    view.view = true;
    doc.applyChanges(view);
    ASSERT_EQ(host.views.size(), 1u);
    EXPECT_EQ(host.views.back(), TechniqueKind::Pom) << "pom meanwhile";
    EXPECT_TRUE(doc.structuresRunning());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    bool ready = false;
    while (!ready && std::chrono::steady_clock::now() < deadline) {
        ready = doc.pollStructures();
        if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(ready) << host.s.statusLine;
    EXPECT_EQ(host.s.statusLine, "structures ready");
    EXPECT_EQ(host.views.back(), TechniqueKind::Cone);
    EXPECT_EQ(doc.drawableView(false).technique.kind, TechniqueKind::Cone);
}

}  // namespace
