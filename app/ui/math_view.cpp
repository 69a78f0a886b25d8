// "Seeing the math" panels (ui/math_view.h): the eye-vector gizmo, the Figure-7 cross-section,
// stats and heat-map controls with the legend, the accuracy table, the pin marker.
// [SECTION] stats, show list   [SECTION] drawing helpers   [SECTION] eye vector
// [SECTION] cross-section   [SECTION] stats panel, heat map   [SECTION] accuracy   [SECTION] entry
#include "ui/math_view.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <glm/glm.hpp>
#include <imgui.h>

#include "core/limits.h"

namespace plab::ui {

// [SECTION] stats, show list ---------------------------------------------------------------------
void FrameStats::add(double frameMs) {
    mMs.push_back(frameMs);
    while (mMs.size() > mCapacity) mMs.pop_front();
}
double FrameStats::minMs() const { return mMs.empty() ? 0.0 : *std::min_element(mMs.begin(), mMs.end()); }
double FrameStats::maxMs() const { return mMs.empty() ? 0.0 : *std::max_element(mMs.begin(), mMs.end()); }
double FrameStats::avgMs() const {
    return mMs.empty() ? 0.0 : std::accumulate(mMs.begin(), mMs.end(), 0.0) / double(mMs.size());
}

std::optional<glm::ivec2> probedPixel(const MathView& view) { return view.pinned ? view.pinned : view.hovered; }

namespace {
// The panels `--show` opens, by name: the one list the option, its help and its error read.
struct PanelName {
    const char* name;
    void (*open)(MathView&);
};
constexpr PanelName kPanels[] = {
    {"eye", [](MathView& v) { v.showEye = true; }},
    {"cross-section", [](MathView& v) { v.showSection = true; }},
    {"stats", [](MathView& v) { v.showStats = true; }},
    {"accuracy", [](MathView& v) { v.showAccuracy = true; }},
    {"shader-editor", [](MathView& v) { v.showShaderEditor = true; }},
    {"variants", [](MathView& v) { v.showVariants = true; }},
    {"heatmap-steps", [](MathView& v) { v.heatMap = HeatMapView::Steps; }},
    {"heatmap-error", [](MathView& v) { v.heatMap = HeatMapView::Error; }},
    {"heatmap-swim", [](MathView& v) { v.heatMap = HeatMapView::Swim; }},
    {"all-answers", [](MathView& v) { v.allAnswers = true; }},
};
}  // namespace

std::string panelNameList() {
    std::string s;
    for (const PanelName& p : kPanels) s += (s.empty() ? "" : ", ") + std::string(p.name);
    return s;
}

std::vector<std::string> applyShowList(MathView& view, const std::string& list) {
    std::vector<std::string> unknown;
    std::stringstream in(list);
    std::string name;
    while (std::getline(in, name, ',')) {
        if (name.empty()) continue;
        const PanelName* found = nullptr;
        for (const PanelName& p : kPanels)
            if (name == p.name) found = &p;
        if (found) found->open(view);
        else unknown.push_back(name);
    }
    return unknown;
}

// [SECTION] drawing helpers ----------------------------------------------------------------------
namespace {

constexpr ImU32 kColT = IM_COL32(235, 80, 80, 255);
constexpr ImU32 kColB = IM_COL32(90, 210, 90, 255);
constexpr ImU32 kColN = IM_COL32(90, 140, 255, 255);
constexpr ImU32 kColE = IM_COL32(255, 230, 60, 255);
constexpr ImU32 kColL = IM_COL32(255, 150, 40, 255);
constexpr ImU32 kColRelief = IM_COL32(120, 105, 90, 255);
constexpr ImU32 kColRay = IM_COL32(255, 230, 60, 255);
constexpr ImU32 kColTn = IM_COL32(255, 120, 40, 255);
constexpr ImU32 kColExact = IM_COL32(60, 230, 120, 255);
constexpr ImU32 kColAnswer = IM_COL32(240, 80, 240, 255);
constexpr ImU32 kColText = IM_COL32(230, 230, 230, 255);

ImU32 techniqueColour(int k) {
    const glm::vec3 c = heatColour(double(k) / double(std::max(kTechniqueCount - 1, 1)));
    return IM_COL32(int(c.r * 255), int(c.g * 255), int(c.b * 255), 255);
}

void arrow(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float thickness) {
    dl->AddLine(a, b, col, thickness);
    const glm::vec2 d(b.x - a.x, b.y - a.y);
    const float len = glm::length(d);
    if (len < 1.0f) return;
    const glm::vec2 u = d / len, n(-u.y, u.x);
    const float head = std::min(9.0f, len * 0.4f);
    const glm::vec2 tip(b.x, b.y), base = tip - u * head;
    dl->AddTriangleFilled(b, ImVec2(base.x + n.x * head * 0.45f, base.y + n.y * head * 0.45f),
                          ImVec2(base.x - n.x * head * 0.45f, base.y - n.y * head * 0.45f), col);
}

const char* overUnder(double signedError) {
    if (signedError > kOverUnderTexels) return "overshoot";
    if (signedError < -kOverUnderTexels) return "undershoot";
    return "on B";
}

// [SECTION] eye vector ---------------------------------------------------------------------------
void eyePanel(MathView& view, const PixelProbe& p) {
    ImGui::Text("Pixel %d,%d %s", p.pixel.x, p.pixel.y, p.pinned ? "(pinned: click the viewport to move)" : "(hover; click to pin)");
    if (p.pinned) {
        ImGui::SameLine();
        if (ImGui::SmallButton("Unpin")) view.pinned.reset();
    }
    if (!p.surface) {
        ImGui::TextDisabled("background: no surface at this pixel");
        return;
    }
    const glm::vec3 E = p.eyeTS;
    const glm::vec3 L = p.frame ? p.frame->lightTS : glm::vec3(0.0f);
    // The gizmo: texture space (T = +u, B = +v, N = +z) in an oblique projection; drag to turn it.
    const float side = 210.0f;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("gizmo", ImVec2(side, side));
    if (ImGui::IsItemActive()) {
        view.gizmoYawDeg += ImGui::GetIO().MouseDelta.x * 0.5f;
        view.gizmoPitchDeg = std::clamp(view.gizmoPitchDeg + ImGui::GetIO().MouseDelta.y * 0.5f, -89.0f, 89.0f);
    }
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(origin, ImVec2(origin.x + side, origin.y + side), IM_COL32(22, 22, 28, 255));
    const float yaw = glm::radians(view.gizmoYawDeg), pitch = glm::radians(view.gizmoPitchDeg);
    const glm::vec2 ax(std::cos(yaw), std::sin(yaw) * std::sin(pitch));
    const glm::vec2 ay(-std::sin(yaw), std::cos(yaw) * std::sin(pitch));
    const glm::vec2 az(0.0f, -std::cos(pitch));
    const glm::vec2 centre(origin.x + side * 0.5f, origin.y + side * 0.62f);
    const float scale = side * 0.36f;
    auto project = [&](glm::vec3 v) {
        const glm::vec2 s = centre + scale * (v.x * ax + v.y * ay + v.z * az);
        return ImVec2(s.x, s.y);
    };
    for (int i = 0; i < 48; ++i) {  // the tangent plane's unit circle
        const float a0 = float(i) / 48.0f * 6.2831853f, a1 = float(i + 1) / 48.0f * 6.2831853f;
        dl->AddLine(project({std::cos(a0), std::sin(a0), 0}), project({std::cos(a1), std::sin(a1), 0}),
                    IM_COL32(80, 80, 95, 255));
    }
    const ImVec2 o = project(glm::vec3(0.0f));
    struct Axis {
        glm::vec3 v;
        ImU32 col;
        const char* name;
    };
    const Axis axes[] = {{{1, 0, 0}, kColT, "T (+u)"}, {{0, 1, 0}, kColB, "B (+v)"}, {{0, 0, 1}, kColN, "N"},
                         {E, kColE, "E"},           {L, kColL, "L"}};
    for (const Axis& a : axes) {
        if (a.v == glm::vec3(0.0f)) continue;
        const ImVec2 tip = project(a.v);
        arrow(dl, o, tip, a.col, a.name[0] == 'E' || a.name[0] == 'L' ? 2.5f : 1.5f);
        dl->AddText(ImVec2(tip.x + 3, tip.y - 7), a.col, a.name);
    }
    if (E.z > 0.0f)  // E's shadow on the plane: the direction the ray's offset goes (-E.xy travels)
        dl->AddLine(o, project({E.x, E.y, 0.0f}), IM_COL32(255, 230, 60, 110), 1.0f);
    ImGui::SameLine();
    ImGui::BeginGroup();
    const float angle = glm::degrees(std::acos(std::clamp(E.z, -1.0f, 1.0f)));
    ImGui::TextColored(ImVec4(1.0f, 0.9f, 0.25f, 1.0f), "E  %+.4f %+.4f %+.4f", E.x, E.y, E.z);
    ImGui::Text("   %.1f deg from N, |E.xy/E.z| %.3f", angle, E.z > 0 ? std::hypot(E.x, E.y) / E.z : 0.0f);
    if (p.frame && L != glm::vec3(0.0f))
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.15f, 1.0f), "L  %+.4f %+.4f %+.4f", L.x, L.y, L.z);
    else
        ImGui::TextDisabled("L  (no light)");
    ImGui::Text("To %.5f %.5f", p.To.x, p.To.y);
    ImGui::Text("GPU uv %.5f %.5f (%s)", p.gpuUv.x, p.gpuUv.y, techniqueName(p.current));
    ImGui::Text("GPU steps %d", p.gpuSteps);
    if (p.frame) {
        const FragmentFrame& f = *p.frame;
        ImGui::Separator();
        ImGui::TextDisabled("world frame (CPU ray cast)");
        ImGui::Text("dP/du %+.3f %+.3f %+.3f", f.dPdu.x, f.dPdu.y, f.dPdu.z);
        ImGui::Text("dP/dv %+.3f %+.3f %+.3f", f.dPdv.x, f.dPdv.y, f.dPdv.z);
        ImGui::Text("n     %+.3f %+.3f %+.3f", f.normal.x, f.normal.y, f.normal.z);
        ImGui::Text("E (CPU) %+.4f %+.4f %+.4f", f.eyeTS.x, f.eyeTS.y, f.eyeTS.z);
    }
    ImGui::EndGroup();
}

// [SECTION] cross-section ------------------------------------------------------------------------
void sectionPanel(MathView& view, const PixelProbe& p) {
    const CrossSection& x = p.section;
    if (!p.surface || !x.valid) {
        ImGui::TextDisabled(p.surface ? "E.z <= 0: no ray into the relief here" : "background: no surface here");
        return;
    }
    ImGui::Checkbox("Every technique's answer", &view.allAnswers);
    const SectionAnswer* current = nullptr;
    const SectionAnswer* tn = nullptr;
    for (const SectionAnswer& a : x.answers) {
        if (a.kind == p.current) current = &a;
        if (a.kind == TechniqueKind::Parallax) tn = &a;
    }
    auto errorLine = [](const char* what, const SectionAnswer& a) {
        if (a.errorTexels && a.signedErrorTexels)
            ImGui::Text("%s: error %.3f texels, %s %+.3f along the ray, %d fetches", what, *a.errorTexels,
                        overUnder(*a.signedErrorTexels), *a.signedErrorTexels, int(a.samples.size()));
        else
            ImGui::Text("%s: no exact hit here (budget), %d fetches", what, int(a.samples.size()));
    };
    if (current) errorLine(techniqueName(current->kind), *current);
    if (tn && tn != current) errorLine("parallax Tn", *tn);

    const float width = std::max(ImGui::GetContentRegionAvail().x, 200.0f);
    const float height = std::max(ImGui::GetContentRegionAvail().y - 4.0f, 150.0f);
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("section", ImVec2(width, height));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(o, ImVec2(o.x + width, o.y + height), true);
    dl->AddRectFilled(o, ImVec2(o.x + width, o.y + height), IM_COL32(18, 20, 26, 255));
    const double t0 = x.profile.front().t, t1 = x.profile.back().t;
    const double span = std::max(x.zTop - x.zBottom, 1e-4);
    const double z0 = x.zBottom - 0.12 * span, z1 = x.zTop + 0.18 * span;
    const float pad = 8.0f;
    auto at = [&](SectionPoint q) {
        return ImVec2(o.x + pad + float((q.t - t0) / std::max(t1 - t0, 1e-9)) * (width - 2 * pad),
                      o.y + float((z1 - q.z) / (z1 - z0)) * height);
    };
    const float bottom = o.y + height;
    const ImDrawListFlags oldFlags = dl->Flags;
    dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;  // adjacent strips: no seams between them
    for (size_t i = 1; i < x.profile.size(); ++i) {  // the relief, filled below its profile
        const ImVec2 a = at(x.profile[i - 1]), b = at(x.profile[i]);
        dl->AddQuadFilled(a, b, ImVec2(b.x, bottom), ImVec2(a.x, bottom), kColRelief);
    }
    dl->Flags = oldFlags;
    for (size_t i = 1; i < x.profile.size(); ++i)
        dl->AddLine(at(x.profile[i - 1]), at(x.profile[i]), IM_COL32(200, 180, 150, 255), 1.5f);
    // The slab and the polygon (z = 0, where the reference plane lies).
    const struct {
        double z;
        ImU32 col;
        const char* label;
    } levels[] = {{x.zTop, IM_COL32(120, 120, 140, 255), "s(1-r)"},
                  {0.0, IM_COL32(200, 200, 220, 255), "polygon"},
                  {x.zBottom, IM_COL32(120, 120, 140, 255), "-s r"}};
    for (const auto& l : levels) {
        if (l.label[0] != 'p' && std::abs(l.z) < 1e-12) continue;  // r = 0 or 1: that bound is the polygon
        const ImVec2 a = at({t0, l.z}), b = at({t1, l.z});
        dl->AddLine(a, b, l.col, 1.0f);
        dl->AddText(ImVec2(b.x - 60, a.y - 15), l.col, l.label);
    }
    // The eye ray: from above the slab (the eye's side) to where it leaves the slab.
    const double tAbove = x.rayEntry.t - (x.rayExit.t - x.rayEntry.t) * 0.12;
    const ImVec2 eyeEnd = at({tAbove, x.tPerZ > 0 ? -tAbove / x.tPerZ : x.zTop + 0.15 * span});
    arrow(dl, eyeEnd, at(x.rayExit), kColRay, 2.0f);
    dl->AddText(ImVec2(eyeEnd.x + 4, eyeEnd.y + 2), kColRay, "eye ray");
    // To (on the polygon), Tn (plain parallax), B.
    const ImVec2 to = at({0.0, 0.0});
    dl->AddRectFilled(ImVec2(to.x - 4, to.y - 4), ImVec2(to.x + 4, to.y + 4), kColText);
    dl->AddText(ImVec2(to.x - 8, to.y + 5), kColText, "To");
    const auto marker = [&](SectionPoint q, ImU32 col, const char* label, float r, float dy) {
        const ImVec2 c = at(q);
        dl->AddCircleFilled(c, r, col);
        dl->AddCircle(c, r + 1.5f, IM_COL32(0, 0, 0, 255));
        if (label) dl->AddText(ImVec2(c.x + r + 2, c.y + dy), col, label);
    };
    if (view.allAnswers) {
        for (const SectionAnswer& a : x.answers) {
            const int k = int(a.kind);
            const ImVec2 c = at(a.onRay);
            dl->AddLine(ImVec2(c.x, c.y - 7), ImVec2(c.x, c.y + 7), techniqueColour(k), 2.0f);
            dl->AddText(ImVec2(c.x + 3, c.y - 30 - 12.0f * float(k % 4)), techniqueColour(k), techniqueName(a.kind));
        }
    }
    if (current) {
        // The current technique's fetches in order, numbered (labels thinned where they crowd).
        float lastLabelX = -1e9f;
        for (size_t i = 0; i < current->samples.size(); ++i) {
            const ImVec2 c = at(current->samples[i]);
            dl->AddCircleFilled(c, 3.0f, kColAnswer);
            if (c.x - lastLabelX > 14.0f || i + 1 == current->samples.size()) {
                char n[8];
                std::snprintf(n, sizeof n, "%d", int(i + 1));
                dl->AddText(ImVec2(c.x - 3, c.y - 17), kColAnswer, n);
                lastLabelX = c.x;
            }
        }
    }
    if (tn) {
        dl->AddLine(at(tn->onRay), at(tn->onRelief), kColTn, 1.0f);
        marker(tn->onRay, kColTn, "Tn (parallax)", 5.0f, -16.0f);
    }
    if (current && current->kind != TechniqueKind::Parallax)
        marker(current->onRay, kColAnswer, techniqueName(current->kind), 4.5f, 2.0f);
    if (x.exact) marker(*x.exact, kColExact, "B", 5.5f, 2.0f);
    dl->PopClipRect();
    if (ImGui::IsItemHovered()) {
        const float fx = (ImGui::GetIO().MousePos.x - o.x - pad) / (width - 2 * pad);
        ImGui::SetTooltip("t = %.2f texels along the ray's travel", t0 + fx * (t1 - t0));
    }
}

// [SECTION] stats panel, heat map ----------------------------------------------------------------
void statsPanel(MathView& view, const std::optional<PixelProbe>& p, const EditorState& state) {
    ImGui::Text("Frame ms: min %.2f  avg %.2f  max %.2f  (%zu frames)", view.frames.minMs(), view.frames.avgMs(),
                view.frames.maxMs(), view.frames.count());
    ImGui::Text("Resolution scale: %.2f (%dx%d)%s", view.resolutionScale, view.renderSize.x, view.renderSize.y,
                view.resolutionScale < 1.0f ? ", full once the view settles" : "");
    ImGui::SliderFloat("Frame budget (ms)", &view.frameBudgetMs, float(kFrameBudgetRange.min),
                       float(kFrameBudgetRange.max), "%.0f", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("While the view changes, the scene renders at the resolution that keeps a frame within this");
    if (p && p->surface)
        ImGui::Text("Steps at %d,%d: %d (%s, cap %d)", p->pixel.x, p->pixel.y, p->gpuSteps, techniqueName(p->current),
                    stepCap(state.preset.technique));
    else
        ImGui::TextDisabled("Steps: move the cursor over the surface");
    int heat = int(view.heatMap);
    bool changed = ImGui::RadioButton("No heat map", &heat, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("Steps", &heat, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("Error vs B", &heat, 2);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("Swim", &heat, 3);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Texture swim, screen px per degree of view change: the shown point's motion beyond, across "
                          "or against the true point's as the elevation changes (computed once the view settles)");
    view.heatMap = HeatMapView(heat);
    changed |= ImGui::SliderFloat("Heat opacity", &view.heatAlpha, 0.1f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    if (view.heatMap == HeatMapView::Error) {
        changed |= ImGui::Checkbox("In screen pixels", &view.errorInPixels);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("|J^-1 duv|: how far on screen the shown texel is from where it belongs (J: the pixel's "
                              "footprint, dTo/d(x, y))");
        changed |= ImGui::SliderFloat(view.errorInPixels ? "Error scale (px)" : "Error scale (texels)", &view.errorLegendMax,
                                      0.25f, 64.0f, "%.2f", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
        changed |= ImGui::SliderInt("Exact hit every n px", &view.errorStride, 1, 8, "%d", ImGuiSliderFlags_AlwaysClamp);
    }
    if (view.heatMap == HeatMapView::Swim) {
        changed |= ImGui::SliderFloat("Swim scale (px/deg)", &view.swimLegendMax, 0.01f, 16.0f, "%.2f",
                                      ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
        changed |= ImGui::SliderInt("Swim every n px", &view.swimStride, 1, 16, "%d", ImGuiSliderFlags_AlwaysClamp);
    }
    if (changed) view.heatDirty = true;
}

void heatLegend(const MathView& view, glm::vec2 viewPos, glm::vec2 viewSize) {
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    const HeatMapImage& h = view.heatLegend;
    const float barW = 220.0f, barH = 14.0f;
    const ImVec2 a(viewPos.x + 12.0f, viewPos.y + viewSize.y - 44.0f);
    dl->AddRectFilled(ImVec2(a.x - 6, a.y - 22), ImVec2(a.x + barW + 6, a.y + barH + 20), IM_COL32(0, 0, 0, 190));
    for (int i = 0; i < 44; ++i) {
        const glm::vec3 c = heatColour((i + 0.5) / 44.0);
        dl->AddRectFilled(ImVec2(a.x + barW * float(i) / 44.0f, a.y), ImVec2(a.x + barW * float(i + 1) / 44.0f, a.y + barH),
                          IM_COL32(int(c.r * 255), int(c.g * 255), int(c.b * 255), 255));
    }
    const bool error = view.heatMap == HeatMapView::Error, swim = view.heatMap == HeatMapView::Swim;
    char title[96], lo[32], hi[32];
    if (error && view.heatFraction < 1.0f)
        std::snprintf(title, sizeof title, "error vs B: exact hits %.0f%% (from the top)", 100.0 * view.heatFraction);
    else if (swim && view.heatFraction < 1.0f)
        std::snprintf(title, sizeof title, "swim: %.0f%% of the frame", 100.0 * view.heatFraction);
    else if (swim)
        std::snprintf(title, sizeof title, "swim, screen px per degree (max %.2f)", h.dataMax);
    else
        std::snprintf(title, sizeof title,
                      error ? (view.errorInPixels ? "error vs B, screen px (max %.2f)" : "error vs B, texels (max %.2f)")
                            : "steps (height fetches, max %.0f)",
                      h.dataMax);
    std::snprintf(lo, sizeof lo, "%g", h.legendMin);
    std::snprintf(hi, sizeof hi, error || swim ? ">= %.3g" : "%.0f", h.legendMax);
    dl->AddText(ImVec2(a.x, a.y - 18), kColText, title);
    dl->AddText(ImVec2(a.x, a.y + barH + 2), kColText, lo);
    dl->AddText(ImVec2(a.x + barW - ImGui::CalcTextSize(hi).x, a.y + barH + 2), kColText, hi);
}

// [SECTION] accuracy ------------------------------------------------------------------------------
void accuracyPanel(MathView& view, const EditorState& state) {
    if (ImGui::Button("Run accuracy check (low resolution)")) view.accuracyRequested = true;
    if (!view.sweepStatus.empty()) {  // runs over several frames; a change to the view restarts it
        ImGui::ProgressBar(view.sweepFraction, ImVec2(240.0f, 0.0f), view.sweepStatus.c_str());
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) view.cancelSweepRequested = true;
    }
    ImGui::SetNextItemWidth(120.0f);
    ImGui::InputFloat("Error budget (texels)", &view.errorBudgetTexels, 0.1f, 1.0f, "%.2f");
    view.errorBudgetTexels = std::clamp(view.errorBudgetTexels, 0.001f, 1000.0f);
    ImGui::SameLine();
    if (ImGui::Button("Cheapest that meets it")) view.cheapestRequested = true;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Every setting of the bench's sweep over this view, unlit: the fewest texture fetches per "
                          "pixel whose p99 error is within the budget, applied (Ctrl+Z undoes)");
    if (state.history.canUndo(state.preset)) {
        ImGui::SameLine();
        if (ImGui::Button("Undo")) view.undoRequested = true;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Undo %s", state.history.undoLabel(state.preset).c_str());
    }
    if (!view.cheapestNote.empty()) ImGui::TextWrapped("%s", view.cheapestNote.c_str());
    if (!view.accuracy) {
        ImGui::TextDisabled("Renders this view at low resolution with every technique (the bench's machinery).");
        return;
    }
    const AccuracyReport& r = *view.accuracy;
    ImGui::Text("%dx%d, %d timed frames each; error vs the exact hit; * = on the Pareto frontier", r.size.x, r.size.y,
                r.frames);
    if (!r.note.empty()) ImGui::TextDisabled("%s", r.note.c_str());
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit;
    if (!ImGui::BeginTable("accuracy", 8, flags)) return;
    for (const char* h : {"technique", "setting", "p50 tx", "p99 tx", "p99 px", "miss %", "ms", "x flat"})
        ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const AccuracyRow& row : r.rows) {
        ImGui::TableNextRow();
        const bool current = row.kind == state.preset.technique.kind;
        if (current) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(70, 60, 110, 255));
        ImGui::TableNextColumn();
        ImGui::Text("%s%s", row.onFrontier ? "* " : "  ", techniqueName(row.kind));
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row.setting.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", row.errors.p50);
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", row.errors.p99);
        ImGui::TableNextColumn();
        if (row.errorsPx.pixels > 0) ImGui::Text("%.3f", row.errorsPx.p99);
        else ImGui::TextDisabled("-");
        ImGui::TableNextColumn();
        ImGui::Text("%.1f", row.errors.missFraction * 100.0);
        ImGui::TableNextColumn();
        ImGui::Text("%.2f", row.medianMs);
        ImGui::TableNextColumn();
        ImGui::Text("%.2f", row.timeRatio);
    }
    ImGui::EndTable();
    for (const AccuracyRow& row : r.rows)
        if (row.kind == state.preset.technique.kind)
            ImGui::Text("%s (%s) is %s the frontier.", techniqueName(row.kind), row.setting.c_str(),
                        row.onFrontier ? "on" : "NOT on");
}

}  // namespace

// [SECTION] entry ---------------------------------------------------------------------------------
void mathViewMenu(MathView& view) {
    ImGui::MenuItem("Eye vector", nullptr, &view.showEye);
    ImGui::MenuItem("Cross-section", nullptr, &view.showSection);
    ImGui::MenuItem("Stats and heat maps", nullptr, &view.showStats);
    ImGui::MenuItem("Accuracy", nullptr, &view.showAccuracy);
    ImGui::MenuItem("Shader editor", nullptr, &view.showShaderEditor);
    ImGui::MenuItem("Variants (effects)", nullptr, &view.showVariants);
    if (view.pinned && ImGui::MenuItem("Unpin pixel")) view.pinned.reset();
}

void drawMathView(MathView& view, const EditorState& state, glm::vec2 viewPos, glm::vec2 viewSize,
                  const PaneBoxes& panes) {
    const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    if (view.heatMap != HeatMapView::Off && view.heatTexture != 0) {
        ImGui::GetBackgroundDrawList()->AddImage(ImTextureID(uintptr_t(view.heatTexture)), ImVec2(viewPos.x, viewPos.y),
                                                 ImVec2(viewPos.x + viewSize.x, viewPos.y + viewSize.y));
        heatLegend(view, viewPos, viewSize);
    }
    if (view.pinned) {  // the pin marker
        const ImVec2 c(viewPos.x + (float(view.pinned->x) + 0.5f) / scale.x, viewPos.y + (float(view.pinned->y) + 0.5f) / scale.y);
        ImDrawList* fg = ImGui::GetForegroundDrawList();
        fg->AddCircle(c, 9.0f, IM_COL32(0, 0, 0, 255), 0, 4.0f);
        fg->AddCircle(c, 9.0f, IM_COL32(255, 60, 220, 255), 0, 2.0f);
        fg->AddLine(ImVec2(c.x - 15, c.y), ImVec2(c.x - 5, c.y), IM_COL32(255, 60, 220, 255), 2.0f);
        fg->AddLine(ImVec2(c.x + 5, c.y), ImVec2(c.x + 15, c.y), IM_COL32(255, 60, 220, 255), 2.0f);
        fg->AddLine(ImVec2(c.x, c.y - 15), ImVec2(c.x, c.y - 5), IM_COL32(255, 60, 220, 255), 2.0f);
        fg->AddLine(ImVec2(c.x, c.y + 5), ImVec2(c.x, c.y + 15), IM_COL32(255, 60, 220, 255), 2.0f);
    }
    // Each open panel in its pane (laid out by drawEditor this frame; one opened since waits a frame).
    const auto pane = [&](Pane p) -> const std::optional<Box>& { return panes.panes[size_t(p)]; };
    if (view.showEye && pane(Pane::Eye)) {
        if (beginPaneWindow("Eye vector", &view.showEye, *pane(Pane::Eye))) {
            if (view.pixel) eyePanel(view, *view.pixel);
            else ImGui::TextDisabled("Hover over the viewport, or click to pin a pixel.");
        }
        ImGui::End();
    }
    if (view.showSection && pane(Pane::Section)) {
        if (beginPaneWindow("Cross-section (Figure 7)", &view.showSection, *pane(Pane::Section))) {
            if (view.pixel) sectionPanel(view, *view.pixel);
            else ImGui::TextDisabled("Hover over the viewport, or click to pin a pixel.");
        }
        ImGui::End();
    }
    if (view.showStats && pane(Pane::Stats)) {
        if (beginPaneWindow("Stats and heat maps", &view.showStats, *pane(Pane::Stats))) statsPanel(view, view.pixel, state);
        ImGui::End();
    }
    if (view.showAccuracy && pane(Pane::Accuracy)) {
        if (beginPaneWindow("Accuracy", &view.showAccuracy, *pane(Pane::Accuracy))) accuracyPanel(view, state);
        ImGui::End();
    }
}

}  // namespace plab::ui
