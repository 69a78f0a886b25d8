// "Seeing the math": the editor's panels that show what a technique computes at a pixel (eye
// vector gizmo, the Figure-7 cross-section), frame and step stats, heat maps and the accuracy
// table. Data in (filled by the host from the renderer's targets and the core's probe), drawing
// and toggles out; GL-free (the heat map arrives as an ImGui texture id made by the host).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/bench_stats.h"
#include "core/error_budget.h"
#include "core/cross_section.h"
#include "core/heat_map.h"
#include "ui/editor_state.h"
#include "ui/fragment_frame.h"
#include "ui/layout.h"

namespace plab::ui {

// Frame times over the last `capacity` frames; reset when a parameter or the program changes.
class FrameStats {
public:
    explicit FrameStats(size_t capacity = 120) : mCapacity(capacity) {}
    void add(double frameMs);
    void reset() { mMs.clear(); }
    size_t count() const { return mMs.size(); }
    double minMs() const;
    double avgMs() const;
    double maxMs() const;

private:
    size_t mCapacity;
    std::deque<double> mMs;
};

// What the host found at the probed pixel (hovered or pinned).
struct PixelProbe {
    glm::ivec2 pixel{0, 0};  // viewport pixel, (0, 0) = top left
    bool pinned = false;
    bool surface = false;    // false: background there
    glm::vec2 gpuUv{0.0f}, To{0.0f};
    glm::vec3 eyeTS{0.0f};   // from the GPU's target
    int gpuSteps = 0;
    std::optional<FragmentFrame> frame;  // CPU ray cast (for L and the world frame)
    ProbeResult probe;                   // every technique, kind order
    CrossSection section;
    TechniqueKind current = TechniqueKind::Pom;
    int mapWidth = 1, mapHeight = 1;
};

enum class HeatMapView { Off, Steps, Error, Swim };

struct AccuracyRow {
    TechniqueKind kind = TechniqueKind::Flat;
    std::string setting;      // e.g. "max_steps=32"
    ErrorSummary errors;
    PixelErrorSummary errorsPx;  // the same in screen pixels (core/screen_error.h)
    double medianMs = 0.0, timeRatio = 0.0;  // time / flat's
    bool onFrontier = false;
};
struct AccuracyReport {
    glm::ivec2 size{0, 0};  // render size used
    int frames = 0;         // timed frames per technique
    std::vector<AccuracyRow> rows;
    std::string note;       // e.g. what was left out
};

struct MathView {
    bool showEye = false, showSection = false, showStats = false, showAccuracy = false, showShaderEditor = false;
    bool showVariants = false;  // the Variants panel (ui/variants_panel.h)
    bool allAnswers = false;  // cross-section: every technique's answer
    HeatMapView heatMap = HeatMapView::Off;
    float errorLegendMax = 4.0f;  // texels (or px) at the top of the error heat map's scale
    bool errorInPixels = false;   // the error heat map in screen pixels (core/screen_error.h), not texels
    int errorStride = 2;          // exact hit at every n-th pixel
    int swimStride = 4;           // swim (the twin and B at two tilts) at every n-th pixel
    float swimLegendMax = 1.0f;   // px per degree at the top of the swim heat map's scale
    float heatAlpha = 0.85f;
    std::optional<glm::ivec2> pinned;  // viewport pixel; else the hovered one
    std::optional<glm::ivec2> hovered;
    float gizmoYawDeg = -35.0f, gizmoPitchDeg = 25.0f;

    // Filled by the host.
    std::optional<PixelProbe> pixel;
    FrameStats frames;
    float resolutionScale = 1.0f;     // of the scene frame on screen (below 1 while interacting)
    glm::ivec2 renderSize{0, 0};      // its render size
    float frameBudgetMs = 33.0f;      // a setting: the frame time reduced frames aim for (core/frame_budget.h)
    uint64_t heatTexture = 0;  // ImTextureID (GL texture name) of the heat map, 0 = none
    HeatMapImage heatLegend;   // legend range and counts (its rgba is not kept)
    std::optional<AccuracyReport> accuracy;
    bool accuracyRequested = false;  // the host runs it on the next frame
    float errorBudgetTexels = float(kDefaultErrorBudget.value);  // "cheapest that meets": p99 at most this (texels), over the current view
    bool cheapestRequested = false;  // the host runs the sweep (measure/tune.h) and applies the choice
    bool undoRequested = false;      // the host undoes the last applied choice (ui::undoLast)
    std::string cheapestNote;        // what the last "cheapest" run chose, or why nothing
    bool heatDirty = true;           // the host rebuilds the heat map
    // Work the host does over several frames (its worker threads): the error heat map fills in
    // while its exact hits are computed; a sweep (accuracy check or cheapest) shows its phase.
    float heatFraction = 1.0f;         // of the error heat map's exact hits; below 1 while it fills
    std::string sweepStatus;           // "accuracy check: exact hits 40%"; "" when no sweep runs
    float sweepFraction = 0.0f;        // of that phase
    bool cancelSweepRequested = false; // the panel's Cancel: the host drops the sweep
};

// The probed pixel: pinned, else the hovered one.
std::optional<glm::ivec2> probedPixel(const MathView& view);

// "eye, cross-section, stats, ...": every panel name `--show` knows.
std::string panelNameList();
// Parses "--show" names (comma-separated) into `view`; returns the unknown ones.
std::vector<std::string> applyShowList(MathView& view, const std::string& list);

// Panels and overlays (between NewFrame and Render). The viewport rectangle in ImGui coordinates
// (the overlays: heat map, its legend, the pin); the panels in their panes (ui/layout.h).
void drawMathView(MathView& view, const EditorState& state, glm::vec2 viewPos, glm::vec2 viewSize,
                  const PaneBoxes& panes);
// The View menu's items (inside an open BeginMenu).
void mathViewMenu(MathView& view);

}  // namespace plab::ui
