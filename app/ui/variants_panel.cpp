// The Variants panel (ui/variants_panel.h): effect toggles over the preset's "effects" list and
// the core's selection (kept, dropped with reasons), defines and key beside the renderer's key.
#include "ui/variants_panel.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

namespace plab::ui {

bool effectRequested(const Preset& preset, const std::string& name) {
    return std::find(preset.effects.begin(), preset.effects.end(), name) != preset.effects.end();
}

bool setEffectRequested(Preset& preset, const std::string& name, bool on) {
    const bool isDebug = debugViewFromName(name).has_value();
    if (!isDebug && !effectFromName(name)) return false;
    std::vector<std::string>& list = preset.effects;
    const bool present = effectRequested(preset, name);
    // Off: remove it. On: keep its place when present; a debug view replaces any other one.
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](const std::string& n) {
                                  return on ? isDebug && n != name && debugViewFromName(n) : n == name;
                              }),
               list.end());
    if (on && !present) list.push_back(name);
    return true;
}

std::string variantSummary(const ShaderVariant& variant, const EffectSelection& selection) {
    char key[16];
    std::snprintf(key, sizeof key, "0x%05x", unsigned(variant.key()));
    std::string kept;
    const auto add = [&kept](const char* name) {  // appends, no `"," + string` (GCC 12 -Wrestrict)
        if (!kept.empty()) kept += ',';
        kept += name;
    };
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect)) add(info.name);
    if (selection.debug != DebugView::None) add(debugViewName(selection.debug));
    std::string dropped;
    for (const DroppedEffect& d : selection.dropped) dropped += d.name + "(" + d.reason + ");";
    return std::string("key=") + key + " kept=" + (kept.empty() ? "(none)" : kept) +
           " dropped=" + (dropped.empty() ? "(none)" : dropped);
}

namespace {

const DroppedEffect* droppedEntry(const EffectSelection& s, const char* name) {
    for (const DroppedEffect& d : s.dropped)
        if (d.name == name) return &d;
    return nullptr;
}

// One row: the checkbox (requested), then kept / dropped with the reason / not requested.
bool effectRow(Preset& preset, const EffectSelection& selection, const char* name, bool kept, const char* doc) {
    bool on = effectRequested(preset, name);
    const bool changed = ImGui::Checkbox(name, &on) && setEffectRequested(preset, name, on);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", doc);
    ImGui::SameLine(170.0f);
    if (const DroppedEffect* d = droppedEntry(selection, name))
    {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.7f, 0.35f, 1.0f));
        ImGui::TextWrapped("dropped: %s", d->reason.c_str());  // reasons are a line long
        ImGui::PopStyleColor();
    }
    else if (kept)
        ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1.0f), "kept");
    else
        ImGui::TextDisabled("not requested");
    return changed;
}

}  // namespace

bool drawVariantsPanel(EditorState& state, bool& open, const Box& pane) {
    if (!open) return false;
    if (!beginPaneWindow("Variants", &open, pane)) {
        ImGui::End();
        return false;
    }
    Preset& preset = state.preset;
    bool changed = false;
    EffectSelection selection;
    std::string problem;
    try {
        selection = selectEffects(preset);
    } catch (const std::exception& e) {  // a list the reader would refuse: say so, draw the toggles
        problem = e.what();
    }
    ImGui::TextDisabled("effects the preset calls for (tick to request; the filter decides what to simulate)");
    for (const EffectInfo& info : kEffectTable) {
        const std::string doc = std::string(info.cost) + "\nshows: " + info.shows;
        changed |= effectRow(preset, selection, info.name, selection.has(info.effect), doc.c_str());
    }
    for (const DebugViewInfo& info : kDebugViewTable) {
        if (info.view == DebugView::None) continue;
        changed |= effectRow(preset, selection, info.name, selection.debug == info.view,
                             "debug view (one at a time): replaces the colour");
    }
    ImGui::Separator();
    if (!problem.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.45f, 1.0f), "%s", problem.c_str());
    } else {
        ShaderVariant variant = variantFor(preset.technique, selection);
        variant.pow2Repeat = pow2RepeatWalk(variant.technique, preset.wrap, state.rendererMapSize.x,
                                            state.rendererMapSize.y);
        ImGui::Text("variant key 0x%05x (%s)", unsigned(variant.key()), techniqueName(variant.technique));
        if (state.rendererVariantKey != variant.key())
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.45f, 1.0f), "the renderer draws 0x%05x (build failed?)",
                               unsigned(state.rendererVariantKey));
        if (selection.has(Effect::DepthOffset)) ImGui::Text("depth layout: %s", depthLayoutQualifier(selection.depthLayout));
        if (ImGui::TreeNode("Defines")) {
            for (const auto& [name, value] : variant.defines()) ImGui::Text("#define %s %s", name.c_str(), value.c_str());
            ImGui::TreePop();
        }
    }
    ImGui::End();
    return changed;
}

}  // namespace plab::ui
