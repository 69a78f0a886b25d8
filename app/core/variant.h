// Shader variants: which technique and effects a program is compiled with, as a packed key (the
// program cache's key) and as the define preamble. Grows with the effects model (issue 9); for
// now: the technique and `lighting`, which is dropped when the scene has no light.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/preset.h"
#include "core/technique.h"

namespace plab {

struct ShaderVariant {
    TechniqueKind technique = TechniqueKind::Flat;
    bool lighting = false;

    // bits 0-7: technique id; bit 8: lighting.
    uint32_t key() const { return uint32_t(technique) | (lighting ? 1u << 8 : 0u); }
    std::vector<std::pair<std::string, std::string>> defines() const {
        return {{"PLAB_TECHNIQUE", std::to_string(int(technique))},
                {"PLAB_EFFECT_LIGHTING", lighting ? "1" : "0"}};
    }
};

// What the preset's scene can show: `lighting` only when asked for and a light exists.
inline ShaderVariant variantForPreset(const Preset& preset) {
    ShaderVariant v;
    v.technique = preset.technique.kind;
    for (const auto& e : preset.effects)
        if (e == "lighting") v.lighting = preset.light.has_value();
    return v;
}

}  // namespace plab
