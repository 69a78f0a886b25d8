// The editor's state, free of GL and of any window: the preset being edited (the document), its
// saved form (for the '*' in the title), what changed this frame (view / scene / maps), the
// last shader build's messages, the recent list, and the orbit camera's mouse mapping.
// The panels (ui/panels.h) read and change this; the editor (app/editor/editor.cpp) turns it into GL work.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/preset.h"
#include "ui/document_history.h"

namespace plab::ui {

// What a frame's edits require of the renderer, cheapest first.
struct Changes {
    bool view = false;   // technique, camera, light: Renderer::setView
    bool scene = false;  // mesh, wrap: Renderer::setScene (uploads)
    bool maps = false;   // height map / albedo must be regenerated, then setScene
    bool any() const { return view || scene || maps; }
    Changes& operator|=(const Changes& o) {
        view |= o.view;
        scene |= o.scene;
        maps |= o.maps;
        return *this;
    }
};

// A compiler or loader message at the author's file and line (gl's CompileMessage, copied so
// this layer needs no GL).
struct LogMessage {
    std::string file;  // relative to the shader directory; "" when unknown
    int line = 0;
    std::string severity;  // "error" or "warning"
    std::string text;
};
// "file:line: severity: text" (or "severity: text").
std::string formatLogMessage(const LogMessage& m);

struct ShaderStatus {
    bool ok = true;   // the program on screen is the one the files on disk build
    bool stale() const { return !ok; }
    std::vector<LogMessage> messages;  // of the last build (errors and warnings)
    int reloads = 0;                   // successful rebuilds
    int failures = 0;
};

// Requests from the panels and shortcuts to the host loop (GL and file work happen there).
struct Requests {
    bool reload = false;
    bool save = false;
    bool screenshot = false;
    bool quit = false;     // asked (menu, shortcut); the host asks about unsaved changes
    bool quitNow = false;  // confirmed: leave after any save requested with it
    std::optional<std::string> open;
    std::optional<std::string> saveAs;
    std::optional<std::string> textureSet;  // a folder, an image of the set or a base name to find
};


struct EditorState {
    Preset preset;           // the document
    std::string presetPath;  // where it is saved; "" = untitled
    std::string savedJson;   // its serialised form when last opened or saved
    bool dirty = false;      // preset differs from savedJson (kept up to date by the host)
    Camera homeCamera;       // what "Reset view" returns to: the camera as opened
    ShaderStatus shaders;
    std::vector<std::string> recent;  // most recent first
    Requests requests;
    std::string statusLine;  // last thing done ("saved ...", "cannot open ...")

    // The viewport: the part of the window the scene is blitted to, in framebuffer pixels,
    // (0, 0) at the top left. Set by the panels' layout each frame.
    glm::ivec2 viewportPos{0, 0};
    glm::ivec2 viewportSize{1, 1};
    bool showQuitDialog = false;
    uint32_t rendererVariantKey = 0;  // ShaderVariant::key() of the program the renderer draws (host)
    glm::ivec2 rendererMapSize{0, 0};  // the height map it draws (host): maxmip's walk depends on it
    DocumentHistory history;          // undo / redo of every change to `preset` (ui/document_history.h)
};

std::string windowTitle(const EditorState& state);  // "plab - name.json*"

// Keeps at most `limit` entries, most recent first, no duplicates.
void pushRecent(std::vector<std::string>& recent, const std::string& path, size_t limit = 10);

// Orbit camera under the mouse, in viewport pixels. Results stay within core/limits.h.
// Dragging across the viewport's height turns the elevation by 180 degrees (width: azimuth by 360).
void orbitCamera(Camera& camera, glm::vec2 deltaPx, glm::ivec2 viewport);
// Moves the target in the view plane so that the point under the cursor follows it.
void panCamera(Camera& camera, glm::vec2 deltaPx, glm::ivec2 viewport);
// One wheel notch scales the distance (perspective) or visible height (orthographic) by 1.1.
void zoomCamera(Camera& camera, float wheelNotches);

// Replaces the document's technique as one step of the history named `what` (the accuracy
// panel's "cheapest" button), whatever was pending committed first.
void applyTechniqueUndoably(EditorState& state, const TechniqueSettings& technique, std::string what);
// Ctrl+Z / Ctrl+Shift+Z: the document before (after) the last step; false (and nothing changes)
// when there is none. `changes` says what the renderer must redo (changesBetween).
bool undoLast(EditorState& state, Changes* changes = nullptr);
bool redoLast(EditorState& state, Changes* changes = nullptr);

// The preset the renderer draws: the document at the viewport's size.
Preset viewPreset(const EditorState& state);

}  // namespace plab::ui
