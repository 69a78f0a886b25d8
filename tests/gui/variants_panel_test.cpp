// The Variants panel's logic without a window: toggling effects and debug views in a preset's
// "effects" list (one debug view at a time, unknown names refused) and the summary line, which
// must agree with the core's selection.
#include <gtest/gtest.h>

#include "ui/variants_panel.h"

namespace {

TEST(VariantsPanel, TogglesKeepOneDebugViewAndRefuseUnknownNames) {
    plab::Preset p;
    p.effects = {"lighting"};
    struct Step {
        const char* name;
        bool on, accepted;
        std::vector<std::string> after;
    };
    const Step steps[] = {
        {"self_shadow", true, true, {"lighting", "self_shadow"}},
        {"debug_uv", true, true, {"lighting", "self_shadow", "debug_uv"}},
        {"debug_steps", true, true, {"lighting", "self_shadow", "debug_steps"}},  // replaces debug_uv
        {"lighting", false, true, {"self_shadow", "debug_steps"}},
        {"self_shadow", true, true, {"self_shadow", "debug_steps"}},  // already there: not doubled
        {"debug_error", true, false, {"self_shadow", "debug_steps"}},
        {"bloom", true, false, {"self_shadow", "debug_steps"}},
        {"debug_steps", false, true, {"self_shadow"}},
    };
    for (const Step& s : steps) {
        EXPECT_EQ(plab::ui::setEffectRequested(p, s.name, s.on), s.accepted) << s.name;
        EXPECT_EQ(p.effects, s.after) << s.name;
        EXPECT_NO_THROW(plab::parseEffects(p.effects)) << s.name;  // never a list the reader refuses
    }
    EXPECT_TRUE(plab::ui::effectRequested(p, "self_shadow"));
    EXPECT_FALSE(plab::ui::effectRequested(p, "lighting"));
}

TEST(VariantsPanel, SummaryNamesTheKeyKeptAndDroppedEffects) {
    plab::Preset p;
    p.effects = {"lighting", "self_shadow"};
    p.light.reset();  // no light: both dropped
    const plab::EffectSelection s = plab::selectEffects(p);
    const plab::ShaderVariant v = plab::variantFor(p.technique.sanitized().kind, s);
    const std::string line = plab::ui::variantSummary(v, s);
    char key[16];
    std::snprintf(key, sizeof key, "key=0x%05x ", unsigned(v.key()));
    EXPECT_EQ(line.rfind(key, 0), 0u) << line;
    EXPECT_NE(line.find("kept=(none)"), std::string::npos) << line;
    ASSERT_EQ(s.dropped.size(), 2u);
    for (const plab::DroppedEffect& d : s.dropped)
        EXPECT_NE(line.find(d.name + "(" + d.reason + ");"), std::string::npos) << line;
}

}  // namespace
