// Pure editor logic: titles, recent list, log parsing, and the orbit camera's mouse mapping.
#include "ui/editor_state.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/camera.h"
#include "core/limits.h"

namespace plab::ui {

std::string formatLogMessage(const LogMessage& m) {
    std::string out;
    if (!m.file.empty()) out += m.file + ":" + std::to_string(m.line) + ": ";
    out += m.severity + ": " + m.text;
    return out;
}

std::string windowTitle(const EditorState& state) {
    const std::string name =
        state.presetPath.empty() ? "untitled" : std::filesystem::path(state.presetPath).filename().string();
    return "plab - " + name + (state.dirty ? "*" : "");
}

void pushRecent(std::vector<std::string>& recent, const std::string& path, size_t limit) {
    recent.erase(std::remove(recent.begin(), recent.end(), path), recent.end());
    recent.insert(recent.begin(), path);
    if (recent.size() > limit) recent.resize(limit);
}

void orbitCamera(Camera& camera, glm::vec2 deltaPx, glm::ivec2 viewport) {
    const float w = float(std::max(viewport.x, 1)), h = float(std::max(viewport.y, 1));
    float azimuth = camera.azimuthDeg - deltaPx.x / w * 360.0f;
    azimuth = std::remainder(azimuth, 360.0f);  // stays in [-180, 180], inside kAzimuthRange
    camera.azimuthDeg = float(kAzimuthRange.clamp(azimuth, 0.0));
    camera.elevationDeg = float(kElevationRange.clamp(camera.elevationDeg + deltaPx.y / h * 180.0f, 45.0));
}

void panCamera(Camera& camera, glm::vec2 deltaPx, glm::ivec2 viewport) {
    const float h = float(std::max(viewport.y, 1));
    const float aspect = float(std::max(viewport.x, 1)) / h;
    const CameraFrame frame = cameraFrame(camera, aspect);
    const glm::vec3 right = glm::normalize(glm::cross(frame.forward, frame.up));
    // World units per pixel at the target's depth.
    const float visible = camera.projection == Projection::Perspective
                              ? 2.0f * camera.distance * std::tan(glm::radians(camera.fovDeg) * 0.5f)
                              : camera.orthoHeight;
    const float perPx = visible / h;
    const glm::vec3 target = camera.target - right * (deltaPx.x * perPx) + frame.up * (deltaPx.y * perPx);
    for (int i = 0; i < 3; ++i) camera.target[i] = float(std::clamp(double(target[i]), -1e6, 1e6));
}

void zoomCamera(Camera& camera, float wheelNotches) {
    const float factor = std::pow(1.1f, -wheelNotches);
    if (camera.projection == Projection::Perspective)
        camera.distance = float(kDistanceRange.clamp(camera.distance * factor, 2.5));
    else
        camera.orthoHeight = float(kOrthoHeightRange.clamp(camera.orthoHeight * factor, 1.2));
}

void applyTechniqueUndoably(EditorState& state, const TechniqueSettings& technique, std::string what) {
    state.history.observe(state.preset, false);
    state.preset.technique = technique;
    state.history.commit(state.preset, std::move(what));
}

namespace {
bool restore(EditorState& state, const std::optional<Preset>& doc, Changes* changes) {
    if (!doc) return false;
    if (changes) *changes |= changesBetween(state.preset, *doc);
    state.preset = *doc;
    return true;
}
}  // namespace

bool undoLast(EditorState& state, Changes* changes) { return restore(state, state.history.undo(state.preset), changes); }
bool redoLast(EditorState& state, Changes* changes) { return restore(state, state.history.redo(state.preset), changes); }

Preset viewPreset(const EditorState& state) {
    Preset p = state.preset;
    p.renderSize = glm::max(state.viewportSize, glm::ivec2(1));
    return p;
}

}  // namespace plab::ui
