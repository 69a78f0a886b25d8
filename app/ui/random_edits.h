// Random edits of the kinds the editor's controls make (technique and its settings, effects and
// debug views, generator and its parameters, mesh and wrap, light, camera orbit and zoom), each
// within the range its control allows, returned as the Changes the control would return. The
// editor's load test (`plab edit --random-edits N`) feeds them through the editor's own change
// path; no ImGui and no GL here.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "ui/editor_state.h"

namespace plab::ui {

class RandomEditor {
public:
    // Map sizes stay within [16, maxMapSize] texels a side so that the structures a technique
    // builds (cone maps: seconds at 2048^2) keep the test short; the controls allow 4096.
    explicit RandomEditor(uint32_t seed, int maxMapSize = 128);
    // One edit of `state.preset` (or its camera); what it changed.
    Changes apply(EditorState& state);
    // What the last edit did, e.g. "technique.max_steps = 17", for a failure message.
    const std::string& lastEdit() const { return mLast; }

private:
    double uniform(double lo, double hi);
    int integer(int lo, int hi);
    double logUniform(double lo, double hi);

    std::mt19937 mRng;
    int mMaxMapSize;
    std::string mLast;
};

}  // namespace plab::ui
