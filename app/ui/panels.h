// The editor's Dear ImGui panels: menu bar, controls (technique, height map, albedo, mesh, light,
// camera), shader log, preset browser, quit dialog, and the viewport's mouse camera. They read and
// change an EditorState only; the host draws the scene into the viewport rectangle they leave.
#pragma once

#include <string>
#include <vector>

#include "ui/editor_state.h"
#include "ui/layout.h"
#include "ui/math_view.h"
#include "ui/shader_editor.h"

namespace plab::ui {

struct BrowserState {
    bool open = false;
    char path[1024] = {};
    std::string directory;                  // listed directory
    std::vector<std::string> entries;       // *.json files there (names)
};

struct PanelState {
    BrowserState browser;
    bool saveAsOpen = false;
    char saveAsPath[1024] = {};
    PaneLayout layout;            // splitter positions (ui/layout.h), remembered between runs by the host
    PaneBoxes boxes;              // this frame's panes, viewport and splitters (drawEditor lays them out)
    int dragButton = -1;          // mouse button dragging in the viewport, -1 = none
    float dragDistance = 0.0f;    // pixels moved since the button went down (a click pins a pixel)
    MathView math;                // "Seeing the math" panels (ui/math_view.h)
    ShaderEditor shaderEditor;    // in-app shader editing (ui/shader_editor.h), shown by math.showShaderEditor
    glm::vec2 viewPosUi{0.0f}, viewSizeUi{1.0f};  // the viewport in ImGui coordinates
};

// Native key codes (the platform's, e.g. GLFW_KEY_F5) of the editor's shortcuts; the host fills
// them so this layer needs no window-system header.
struct ShortcutKeys {
    int reload = -1;      // F5 (and Ctrl + `reloadAlt`)
    int reloadAlt = -1;   // R
    int screenshot = -1;  // F12
    int resetView = -1;   // Home
    int save = -1;        // Ctrl + S
    int open = -1;        // Ctrl + O
    int quit = -1;        // Ctrl + Q
    int undo = -1;        // Ctrl + Z: undo (the whole document, ui/document_history.h); with Shift: redo
    int redo = -1;        // Ctrl + Y: redo
};
// Turns this frame's key presses into requests (call between NewFrame and Render). Letter
// shortcuts need Ctrl and are ignored while a text field has the keyboard.
Changes applyShortcuts(EditorState& state, PanelState& panels, const ShortcutKeys& keys);

// Draws every panel for this frame (between ImGui::NewFrame and ImGui::Render), lays out the panes
// beside and below the viewport (ui/layout.h; their splitters drag panels.layout) and handles the
// mouse over the viewport (left drag: orbit, right or middle drag: pan, wheel: zoom). Sets
// state.viewportPos/Size; returns what the edits require of the renderer.
Changes drawEditor(EditorState& state, PanelState& panels);

// The math panels and overlays and the shader editor: call after drawEditor (which sets the
// hovered or pinned pixel) once the host has filled panels.math.pixel for it.
void drawMathPanels(EditorState& state, PanelState& panels);

// The controls alone (what drawEditor puts in the sidebar); exposed for reuse.
Changes drawControls(EditorState& state);

// Lists *.json files in `directory`, sorted; empty when it cannot be read.
std::vector<std::string> listPresets(const std::string& directory);

}  // namespace plab::ui
