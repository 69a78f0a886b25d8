// The Variants panel (issue 9): the effects the preset calls for, which the filter keeps and which
// it drops with the rule's reason, the variant's defines and packed key (what `plab variants`
// prints, from the same core functions). Its checkboxes edit the preset's "effects" list; the host
// then switches the variant live (Renderer::setView). GL-free.
#pragma once

#include <cstdint>
#include <string>

#include "core/effects.h"
#include "core/variant.h"
#include "ui/editor_state.h"
#include "ui/layout.h"

namespace plab::ui {

// Whether the preset's "effects" list names `name` (an effect or a debug view).
bool effectRequested(const Preset& preset, const std::string& name);
// Adds or removes `name`. Debug views are one enum: turning one on removes any other. Returns
// false, leaving the list, when `name` is neither an effect nor a debug view.
bool setEffectRequested(Preset& preset, const std::string& name, bool on);

// One line for logs and tests: "key=0x00302 kept=lighting,self_shadow dropped=lod_fade(reason);".
std::string variantSummary(const ShaderVariant& variant, const EffectSelection& selection);

// Draws the panel while `open`, in its pane (ui/layout.h); returns true when the effect list
// changed (a view change for the host).
bool drawVariantsPanel(EditorState& state, bool& open, const Box& pane);

}  // namespace plab::ui
