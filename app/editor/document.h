// The document, one part of the editor (app/editor/editor.cpp wires it): the preset being edited
// and its maps, opened (a preset, a texture set, a mesh file, whatever was dropped), saved, its
// dirty mark, the changes the controls make turned into the renderer's work, the structures its
// technique reads (built on a worker, a fallback drawn meanwhile) and its undo history
// (ui/document_history.h). It knows the editor only through DocumentHost, so it needs no window
// and no GL of its own (tests/gui/document_test.cpp drives it with a host that records).
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"
#include "io/scene_io.h"
#include "ui/editor_state.h"
#include "ui/structure_job.h"

namespace plab::editor {

class DocumentHost {
public:
    virtual ~DocumentHost() = default;
    // The document lives in the editor's state (the panels edit it there): preset, path, saved
    // form, dirty mark, recent list, history, status line.
    virtual ui::EditorState& state() = 0;
    // The renderer's side: a new scene (maps uploaded, the mesh built) or a new view of the one it
    // has. Both throw std::runtime_error (a ShaderBuildError) when the program does not build.
    virtual void uploadScene(const Preset& view, const HeightMap& heightMap, const Image& albedo,
                             const Image& normalMap) = 0;
    virtual void uploadView(const Preset& view) = 0;
    virtual TechniqueKind drawnTechnique() const = 0;  // the technique of the program drawing now
    virtual void sceneChanged() = 0;  // a new scene (maps, mesh, wrap): the parts that follow it
    virtual void buildFailed(const std::exception& e) = 0;  // the program did not build: shown
    virtual void redraw() = 0;        // the scene must be drawn again
    virtual void titleChanged(const std::string& title) = 0;
    virtual void logLine(const std::string& line) = 0;
};

class Document {
public:
    // `wake` is called from a structure worker's thread when it ends (the editor's event loop).
    explicit Document(DocumentHost& host, std::function<void()> wake = {});
    Document(const Document&) = delete;
    Document& operator=(const Document&) = delete;

    // Makes a loaded scene the document (state().presetPath already names it): not dirty, no
    // history, on the renderer. A program that does not build leaves the last good one drawing.
    void adopt(LoadedScene scene);
    // Opens a preset; false (the status line says why, the document unchanged) when it cannot.
    bool open(const std::string& path);
    // A folder, an image of a set or a base name: its maps replace the document's (io/texture_set.h).
    void openTextureSet(const std::string& where);
    // A mesh file replaces the mesh, framed as a preset without a camera position would be.
    void openMeshFile(const std::string& path);
    // Whatever was dropped on the window, by what it is (the last path wins): a folder or an image
    // is a texture set, a .gltf .glb .obj .fbx a mesh, anything else a preset.
    void openDropped(const std::vector<std::string>& paths);
    // Saves the preset (temporary file + rename); false (the status line says why) when it cannot.
    bool save(const std::string& path);

    // What a frame's edits require: maps loaded (on failure the status line says why and the
    // document's maps go back to the ones drawn), the scene uploaded or the view set; the dirty
    // mark and the title follow.
    void applyChanges(const ui::Changes& changes);
    // Once a frame after the controls ran (`held`: a control or a viewport drag is held): a change
    // that has settled becomes one step of the history.
    void observe(bool held);
    // The history's last step undone (the accuracy panel's Undo button, as Ctrl+Z); false when
    // there is none.
    bool undo();

    // The view the renderer may draw now: the document's when its technique's structures are built;
    // else (a worker starts or goes on building them) the last technique drawn with its structures
    // on this map, or pom, with the document's relief and camera. `exactScale`: a new scene uploads
    // the distance volume for the current height scale (a view change rescales the uploaded one).
    Preset drawableView(bool exactScale);
    // Once a loop: a finished structure goes to the renderer and the document's technique draws;
    // the status line says what is on its way meanwhile. True when a frame should be drawn.
    bool pollStructures();
    void noteFrame();  // a frame was drawn (counted while a structure builds)

    const HeightMap& heightMap() const { return mHeightMap; }
    const Image& albedo() const { return mAlbedo; }
    bool structuresRunning() const { return mStructures.running(); }
    const ui::StructureJob& structures() const { return mStructures; }
    // Bumped by every change to the view, scene or maps; the scene's by every new scene.
    uint64_t version() const { return mVersion; }
    uint64_t sceneGeneration() const { return mSceneGeneration; }

private:
    void newScene();
    void updateDirty();

    DocumentHost& mHost;
    HeightMap mHeightMap;
    Image mAlbedo;
    Image mNormalMap;  // decoded; empty when the preset names none
    Preset mUploaded;  // the preset whose maps are on the GPU: restored when new maps fail to load
    uint64_t mVersion = 0;
    uint64_t mSceneGeneration = 0;

    // Structures (cone map, distance volume, pyramid) are built by a worker (ui/structure_job.h);
    // meanwhile the renderer draws a fallback technique (drawableView) and the status line says so.
    uint64_t mMapHash = 0;  // mHeightMap.contentHash(), once per map
    ui::StructureJob mStructures;
    std::optional<TechniqueSettings> mLastDrawable;  // the last technique drawn with its structures (this map)
    int mFramesWhileBuilding = 0;
    std::optional<TechniqueKind> mLoggedFallback;  // the technique whose fallback was last logged
};

}  // namespace plab::editor
