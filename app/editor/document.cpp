// The editor's document (editor/document.h): opening, saving, the dirty mark, the controls' changes
// and the structures the technique reads. No GL here: the renderer is the host's.
// [SECTION] open   [SECTION] save, dirty   [SECTION] changes, history   [SECTION] structures
#include "editor/document.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "core/camera.h"
#include "core/mesh.h"
#include "core/technique.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/preset_io.h"
#include "io/texture_set.h"

namespace plab::editor {

Document::Document(DocumentHost& host, std::function<void()> wake) : mHost(host), mStructures(std::move(wake)) {}

// [SECTION] open ---------------------------------------------------------------------------------
void Document::adopt(LoadedScene scene) {
    ui::EditorState& s = mHost.state();
    s.preset = scene.preset;
    s.homeCamera = scene.preset.camera;
    s.savedJson = presetToJson(scene.preset, s.presetPath);
    s.dirty = false;
    s.history.reset(s.preset);  // a new document: nothing to undo
    mHeightMap = std::move(scene.heightMap);
    mMapHash = mHeightMap.contentHash();
    mLastDrawable.reset();
    mAlbedo = std::move(scene.albedo);
    mNormalMap = std::move(scene.normalMap);
    mUploaded = s.preset;
    newScene();
    if (!s.presetPath.empty()) ui::pushRecent(s.recent, s.presetPath);
    try {
        mHost.uploadScene(drawableView(true), mHeightMap, mAlbedo, mNormalMap);
    } catch (const std::runtime_error& e) {
        mHost.buildFailed(e);
    }
    mHost.redraw();
    mHost.titleChanged(ui::windowTitle(s));
}

bool Document::open(const std::string& path) {
    ui::EditorState& s = mHost.state();
    try {
        LoadedScene scene = loadScene(path);
        s.presetPath = path;
        adopt(std::move(scene));
        s.statusLine = "opened " + path;
        return true;
    } catch (const std::exception& e) {
        s.statusLine = fmt::format("cannot open: {}", e.what());
        return false;
    }
}

void Document::openTextureSet(const std::string& where) {
    ui::EditorState& s = mHost.state();
    try {
        const TextureSet set = findTextureSet(where);
        applyTextureSet(set, s.preset);
        s.statusLine = "texture set " + set.summary();
        mHost.logLine(s.statusLine);
        ui::Changes maps;
        maps.maps = true;
        applyChanges(maps);  // a map that does not load: "maps: ..." and the previous maps kept
    } catch (const TextureSetError& e) {
        s.statusLine = e.what();
        mHost.logLine(s.statusLine);
    }
}

void Document::openMeshFile(const std::string& path) {
    ui::EditorState& s = mHost.state();
    try {
        auto mesh = std::make_shared<const Mesh>(loadMeshFile(path));
        s.preset.mesh.file = path;
        s.preset.mesh.fileMesh = mesh;
        const MeshBounds b = meshBounds(*mesh);
        frameBounds(s.preset.camera, b.lo, b.hi);
        s.statusLine = "mesh file " + path;
        mHost.logLine(s.statusLine);
        ui::Changes scene;
        scene.scene = true;
        applyChanges(scene);
    } catch (const MeshFileError& e) {
        s.statusLine = e.what();
        mHost.logLine(s.statusLine);
    }
}

void Document::openDropped(const std::vector<std::string>& paths) {
    if (paths.empty()) return;
    const std::string& path = paths.back();
    std::error_code ec;
    std::string ext = std::filesystem::path(path).extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    const bool image = std::find(kTextureExtensions.begin(), kTextureExtensions.end(), ext) != kTextureExtensions.end();
    const bool mesh = ext == "gltf" || ext == "glb" || ext == "obj" || ext == "fbx";
    if (std::filesystem::is_directory(path, ec) || image)
        openTextureSet(path);
    else if (mesh)
        openMeshFile(path);
    else
        open(path);
}

// [SECTION] save, dirty --------------------------------------------------------------------------
bool Document::save(const std::string& path) {
    ui::EditorState& s = mHost.state();
    try {
        savePreset(s.preset, path);  // temporary file + rename; refuses what would not load
        s.presetPath = path;
        s.savedJson = presetToJson(s.preset, path);
        ui::pushRecent(s.recent, path);
        s.statusLine = "saved " + path;
        updateDirty();
        mHost.logLine("saved " + path);
        return true;
    } catch (const std::exception& e) {
        s.statusLine = fmt::format("not saved: {}", e.what());
        return false;
    }
}

void Document::updateDirty() {
    ui::EditorState& s = mHost.state();
    s.dirty = presetToJson(s.preset, s.presetPath) != s.savedJson;
    mHost.titleChanged(ui::windowTitle(s));
}

// [SECTION] changes, history ---------------------------------------------------------------------
void Document::applyChanges(const ui::Changes& changes) {
    if (!changes.any()) return;
    ui::EditorState& s = mHost.state();
    ++mVersion;
    try {
        if (changes.maps) {
            try {
                HeightMap heightMap = loadHeightMap(s.preset.heightMap);
                Image albedo = loadAlbedo(s.preset.albedo, heightMap);
                Image normalMap = s.preset.normalMap ? loadNormalMap(*s.preset.normalMap) : Image();
                mHeightMap = std::move(heightMap);
                mMapHash = mHeightMap.contentHash();
                mLastDrawable.reset();
                mAlbedo = std::move(albedo);
                mNormalMap = std::move(normalMap);
            } catch (const std::exception& e) {
                s.statusLine = fmt::format("maps: {}", e.what());
                s.preset.heightMap = mUploaded.heightMap;
                s.preset.albedo = mUploaded.albedo;
                s.preset.normalMap = mUploaded.normalMap;
                return;
            }
        }
        if (changes.maps || changes.scene) {
            mHost.uploadScene(drawableView(true), mHeightMap, mAlbedo, mNormalMap);
            newScene();
        } else {
            mHost.uploadView(drawableView(false));
        }
        mUploaded = s.preset;
    } catch (const std::runtime_error& e) {
        mHost.buildFailed(e);
    }
    mHost.redraw();
    updateDirty();
}

void Document::observe(bool held) {
    ui::EditorState& s = mHost.state();
    s.history.observe(s.preset, held);
}

bool Document::undo() {
    ui::Changes undone;
    if (!ui::undoLast(mHost.state(), &undone)) return false;
    mHost.state().statusLine = "undone";
    applyChanges(undone);
    return true;
}

void Document::newScene() {
    ++mSceneGeneration;
    ++mVersion;
    mHost.sceneChanged();
}

// [SECTION] structures ---------------------------------------------------------------------------
Preset Document::drawableView(bool exactScale) {
    Preset v = ui::viewPreset(mHost.state());
    const ui::StructureKey key = ui::structureKey(v.technique, mHeightMap, mMapHash, v.wrap, exactScale);
    if (mStructures.ready(key, v.technique, mHeightMap, v.wrap)) {
        mLastDrawable = v.technique;
        return v;
    }
    TechniqueSettings fallback;
    fallback.kind = TechniqueKind::Pom;
    if (mLastDrawable &&
        mStructures.built(ui::structureKey(*mLastDrawable, mHeightMap, mMapHash, v.wrap, exactScale)))
        fallback = *mLastDrawable;
    fallback.heightScale = v.technique.heightScale;
    fallback.referencePlane = v.technique.referencePlane;
    if (mLoggedFallback != v.technique.kind) {
        mHost.logLine(fmt::format("structure building: {} for {}; drawing {} meanwhile", mStructures.buildingName(),
                                  techniqueName(v.technique.kind), techniqueName(fallback.kind)));
        mLoggedFallback = v.technique.kind;
    }
    v.technique = fallback;
    return v;
}

bool Document::pollStructures() {
    ui::EditorState& s = mHost.state();
    switch (mStructures.poll()) {
        case ui::StructureJob::Poll::Finished:
            mHost.logLine(fmt::format("structure ready: {} frames drawn meanwhile", mFramesWhileBuilding));
            mFramesWhileBuilding = 0;
            mLoggedFallback.reset();
            try {
                mHost.uploadView(drawableView(false));
            } catch (const std::runtime_error& e) {
                mHost.buildFailed(e);
            }
            mHost.redraw();
            s.statusLine = "structures ready";
            return true;
        case ui::StructureJob::Poll::Failed:
            s.statusLine = "cannot build: " + mStructures.error();
            mHost.logLine(s.statusLine);
            return true;
        case ui::StructureJob::Poll::Running:
            s.statusLine = fmt::format("{} for {} on its way ({:.0f}%, {:.1f} s): drawing {} meanwhile",
                                       mStructures.buildingName(), techniqueName(s.preset.technique.kind),
                                       100.0f * mStructures.progress(), mStructures.elapsedSeconds(),
                                       techniqueName(mHost.drawnTechnique()));
            return false;
        default: return false;
    }
}

void Document::noteFrame() {
    if (mStructures.running()) ++mFramesWhileBuilding;
}

}  // namespace plab::editor
