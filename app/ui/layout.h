// The editor's panes (issue 24 item 4): the math panels sit in fixed panes beside and below the
// scene instead of floating over it. Controls on the left, the viewport in the middle (shrunk to
// fit, its aspect that of the whole scene area), a side pane on the right for the eye vector, stats,
// accuracy, variants and shader editor (stacked), a bottom pane under the viewport for the
// cross-section and the shader log; three splitters size them. The layout (splitters, open panes)
// is remembered in `$XDG_CONFIG_HOME/plab/layout.json` (else `$HOME/.config/plab`). GL-free; the
// geometry (layOut) and the file's text are plain functions, drawn by ui/panels.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace plab::ui {

struct MathView;

enum class Pane { Eye, Stats, Accuracy, Variants, ShaderEditor, Section, Log };
inline constexpr size_t kPaneCount = 7;
enum class PaneWhere { Side, Bottom };

// The one table of panes: the layout file's and `--show`'s name, where it sits, and its share of
// the side pane's height among the open ones (or of the bottom pane's width).
struct PaneInfo {
    Pane pane;
    const char* name;
    PaneWhere where;
    float weight;
};
inline constexpr std::array<PaneInfo, kPaneCount> kPaneTable{{
    {Pane::Eye, "eye", PaneWhere::Side, 250.0f},
    {Pane::Stats, "stats", PaneWhere::Side, 190.0f},
    {Pane::Accuracy, "accuracy", PaneWhere::Side, 330.0f},
    {Pane::Variants, "variants", PaneWhere::Side, 300.0f},
    {Pane::ShaderEditor, "shader-editor", PaneWhere::Side, 520.0f},
    {Pane::Section, "cross-section", PaneWhere::Bottom, 3.0f},
    {Pane::Log, "log", PaneWhere::Bottom, 2.0f},  // shown while the last build has messages; not remembered
}};
const PaneInfo& paneInfo(Pane pane);
// The MathView flag that opens a pane (nullptr for the log, which the shader build opens).
bool* paneOpenFlag(MathView& view, Pane pane);

// Splitter positions, in ImGui units (pixels at a framebuffer scale of 1).
struct PaneLayout {
    float controlsWidth = 340.0f;  // the controls on the left
    float sideWidth = 460.0f;      // the side pane on the right
    float bottomHeight = 300.0f;   // the bottom pane under the viewport
    bool operator==(const PaneLayout&) const = default;
};
inline constexpr float kPaneSizeMin = 100.0f, kPaneSizeMax = 8192.0f;  // what the file may hold
inline constexpr float kSplitterWidth = 6.0f;

struct Box {
    float x = 0.0f, y = 0.0f, w = 0.0f, h = 0.0f;
    bool operator==(const Box&) const = default;
};

// Where everything is this frame.
struct PaneBoxes {
    Box controls, viewport;
    Box scene;  // the viewport's area when no pane is open: its aspect is the viewport's
    std::optional<Box> controlsSplitter, sideSplitter, bottomSplitter;
    std::array<std::optional<Box>, kPaneCount> panes;  // by Pane; set for the open ones
    // What each splitter's size is on screen (after clamping to the window): a drag starts there.
    float controlsWidth = 0.0f, sideWidth = 0.0f, bottomHeight = 0.0f;
};

// The geometry for a display of `displayW x displayH` with `top` taken by the menu bar. The
// viewport is the largest rectangle of the scene area's aspect that fits beside the open panes,
// centred in the room they leave; with no pane open it is the scene area. Splitter sizes are
// clamped so that every open pane and the viewport keep some room.
PaneBoxes layOut(const PaneLayout& layout, const std::array<bool, kPaneCount>& open, float displayW, float displayH,
                 float top);
std::array<bool, kPaneCount> openPanes(const MathView& view, bool logShown);

// Begins the ImGui window of a pane fixed at `box` (no moving, resizing or collapsing; `open`
// gives it a close button, nullptr none). Always pair with ImGui::End().
bool beginPaneWindow(const char* title, bool* open, const Box& box);

// The layout file: `{"plab_layout": 1, "controls_width": W, "side_width": W, "bottom_height": H,
// "open": ["eye", ...]}`. A bad file is refused whole with LayoutError, one line naming the file
// and the JSON path ("FILE: /side_width: ..."); the caller then keeps the defaults.
struct LayoutError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
std::string layoutToJson(const PaneLayout& layout, const MathView& view);
// Sets `layout` and the open panes of `view` (the others closed) from `text`; on LayoutError
// neither is changed.
void layoutFromJson(const std::string& text, const std::string& file, PaneLayout& layout, MathView& view);

// `$XDG_CONFIG_HOME/plab/layout.json` when XDG_CONFIG_HOME is set to an absolute path, else
// `$HOME/.config/plab/layout.json`; nullopt when neither is set.
std::optional<std::string> layoutFilePath();

}  // namespace plab::ui
