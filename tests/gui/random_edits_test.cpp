// The random editor the load test drives the editor with (ui/random_edits.h): every edit stays
// within what the controls allow, so the preset it leaves always saves and loads again, and the
// edits cover every kind of change (view, scene, maps).
#include <gtest/gtest.h>

#include "io/preset_io.h"
#include "ui/random_edits.h"

namespace {

TEST(RandomEdits, TenThousandEditsLeaveAPresetThatLoadsAndCoverEveryKindOfChange) {
    plab::ui::EditorState state;
    plab::ui::RandomEditor editor(20261215u);
    int view = 0, scene = 0, maps = 0;
    for (int i = 0; i < 10000; ++i) {
        const plab::ui::Changes c = editor.apply(state);
        ASSERT_TRUE(c.any()) << "edit " << i << ": " << editor.lastEdit();
        view += c.view;
        scene += c.scene;
        maps += c.maps;
        if (i % 50 == 0 || i == 9999) {
            const std::string text = plab::presetToJson(state.preset, "random.json");
            try {
                plab::parsePreset(text, "random.json", /*checkFiles=*/false);
            } catch (const std::exception& e) {
                FAIL() << "edit " << i << " (" << editor.lastEdit() << ") left a preset that does not load: "
                       << e.what();
            }
        }
    }
    EXPECT_GT(view, 5000);
    EXPECT_GT(scene, 200);
    EXPECT_GT(maps, 800);
}

}  // namespace
