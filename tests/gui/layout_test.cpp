// The editor's panes (ui/layout.h): the geometry (the viewport keeps the scene area's aspect and
// never lies under a pane), the splitters dragged through Dear ImGui with no window, the layout
// file's text both ways and its one-line errors, where the file lives, and in the real editor
// under Xvfb that a layout is remembered between runs and a corrupt file gives its one line, the
// defaults, and is left as it is.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include "test_paths.h"
#include <imgui.h>

#include "ui/layout.h"
#include "ui/math_view.h"
#include "ui/panels.h"

namespace {
namespace fs = std::filesystem;
using plab::ui::Box;
using plab::ui::Pane;

bool inside(const Box& in, const Box& out) {
    return in.x >= out.x && in.y >= out.y && in.x + in.w <= out.x + out.w && in.y + in.h <= out.y + out.h;
}
bool overlap(const Box& a, const Box& b) {
    return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

std::array<bool, plab::ui::kPaneCount> panes(std::initializer_list<Pane> open) {
    std::array<bool, plab::ui::kPaneCount> a{};
    for (Pane p : open) a[size_t(p)] = true;
    return a;
}

TEST(PaneLayout, WithNoPaneOpenTheViewportIsTheSceneArea) {
    const plab::ui::PaneBoxes b = plab::ui::layOut({}, panes({}), 1280, 720, 19);
    EXPECT_EQ(b.viewport, b.scene);
    EXPECT_EQ(b.scene, (Box{346, 19, 934, 701}));
    EXPECT_FALSE(b.sideSplitter);
    EXPECT_FALSE(b.bottomSplitter);
}

// Each case opens some panes at some splitter positions: every open pane has its box, none
// overlaps the viewport or another, and the viewport keeps the scene area's aspect.
struct GeometryCase {
    const char* name;
    std::initializer_list<Pane> open;
    plab::ui::PaneLayout layout;
    float w, h;
};
const GeometryCase kGeometry[] = {
    {"side", {Pane::Eye}, {}, 1280, 720},
    {"bottom", {Pane::Section}, {}, 1280, 720},
    {"both", {Pane::Eye, Pane::Stats, Pane::Accuracy, Pane::Section, Pane::Log}, {}, 1280, 720},
    {"every side pane", {Pane::Eye, Pane::Stats, Pane::Accuracy, Pane::Variants, Pane::ShaderEditor}, {}, 1600, 900},
    {"splitters past the window", {Pane::Eye, Pane::Section}, {5000, 5000, 5000}, 900, 600},
    {"small window", {Pane::Eye, Pane::Section}, {}, 480, 320},
};

TEST(PaneLayout, PanesSitBesideTheViewportWhichKeepsItsAspect) {
    for (const GeometryCase& c : kGeometry) {
        SCOPED_TRACE(c.name);
        const auto open = panes(c.open);
        const plab::ui::PaneBoxes b = plab::ui::layOut(c.layout, open, c.w, c.h, 19);
        const Box window{0, 19, c.w, c.h - 19};
        EXPECT_TRUE(inside(b.viewport, b.scene));
        EXPECT_NEAR(b.viewport.w / b.viewport.h, b.scene.w / b.scene.h, 2.0 / b.viewport.h);
        EXPECT_GE(b.viewport.w, 60.0f);
        for (size_t i = 0; i < open.size(); ++i) {
            ASSERT_EQ(b.panes[i].has_value(), open[i]) << i;
            if (!open[i]) continue;
            EXPECT_TRUE(inside(*b.panes[i], window)) << i;
            EXPECT_GT(b.panes[i]->w * b.panes[i]->h, 0.0f) << i;
            EXPECT_FALSE(overlap(*b.panes[i], b.viewport)) << i;
            EXPECT_FALSE(overlap(*b.panes[i], b.controls)) << i;
            for (size_t j = i + 1; j < open.size(); ++j)
                if (open[j]) {
                    EXPECT_FALSE(overlap(*b.panes[i], *b.panes[j])) << i << " " << j;
                }
        }
    }
}

TEST(PaneLayout, SplittersSetThePaneSizes) {
    plab::ui::PaneLayout layout;
    layout.controlsWidth = 300;
    layout.sideWidth = 500;
    layout.bottomHeight = 250;
    const plab::ui::PaneBoxes b = plab::ui::layOut(layout, panes({Pane::Eye, Pane::Section}), 1600, 900, 19);
    EXPECT_EQ(b.controls.w, 300);
    EXPECT_EQ(b.panes[size_t(Pane::Eye)]->w, 500);
    EXPECT_EQ(b.panes[size_t(Pane::Eye)]->x, 1100);
    EXPECT_EQ(b.panes[size_t(Pane::Section)]->h, 250);
    EXPECT_EQ(b.panes[size_t(Pane::Section)]->y + 250, 900);
}

TEST(LayoutFile, RoundTripsThroughItsText) {
    plab::ui::PaneLayout layout;
    layout.controlsWidth = 333;
    layout.sideWidth = 512;
    layout.bottomHeight = 222;
    plab::ui::MathView view;
    view.showEye = view.showSection = view.showShaderEditor = true;
    const std::string text = plab::ui::layoutToJson(layout, view);
    plab::ui::PaneLayout read;
    plab::ui::MathView back;
    back.showStats = true;  // closed by the file
    plab::ui::layoutFromJson(text, "layout.json", read, back);
    EXPECT_EQ(read, layout);
    EXPECT_TRUE(back.showEye && back.showSection && back.showShaderEditor);
    EXPECT_FALSE(back.showStats || back.showAccuracy || back.showVariants);
    EXPECT_EQ(plab::ui::layoutToJson(read, back), text);
}

struct BadFile {
    const char* text;
    const char* error;  // the whole message after "f.json: "
};
const BadFile kBadFiles[] = {
    {"{", "not JSON: "},
    {"[]", "/: expected an object"},
    {"{}", "/plab_layout: missing: not a plab layout file"},
    {R"({"plab_layout": 2})", "/plab_layout: version 2 is newer than this plab reads (1)"},
    {R"({"plab_layout": 1, "side_width": "wide"})", "/side_width: expected a number"},
    {R"({"plab_layout": 1, "bottom_height": 5})", "/bottom_height: 5 is outside [100, 8192]"},
    {R"({"plab_layout": 1, "open": "eye"})", "/open: expected an array of pane names"},
    {R"({"plab_layout": 1, "open": ["eye", "log"]})", "/open/1: unknown pane \"log\" (known: eye, stats, accuracy, "
                                                       "variants, shader-editor, cross-section)"},
    {R"({"plab_layout": 1, "a/b": 1})", "/a~1b: unknown key"},
};

TEST(LayoutFile, ABadFileIsRefusedInOneLineNamingTheFileAndPathAndChangesNothing) {
    for (const BadFile& c : kBadFiles) {
        SCOPED_TRACE(c.text);
        plab::ui::PaneLayout layout;
        plab::ui::MathView view;
        view.showStats = true;
        try {
            plab::ui::layoutFromJson(c.text, "f.json", layout, view);
            ADD_FAILURE() << "accepted";
        } catch (const plab::ui::LayoutError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(std::string("f.json: ") + c.error, 0), 0u) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
        EXPECT_EQ(layout, plab::ui::PaneLayout{});
        EXPECT_TRUE(view.showStats);
    }
}

// Sets (or, with nullopt, unsets) an environment variable for a scope.
class ScopedEnv {
public:
    ScopedEnv(const char* name, std::optional<std::string> value) : mName(name) {
        if (const char* old = std::getenv(name)) mOld = old;
        if (value) setenv(name, value->c_str(), 1);
        else unsetenv(name);
    }
    ~ScopedEnv() {
        if (mOld) setenv(mName, mOld->c_str(), 1);
        else unsetenv(mName);
    }

private:
    const char* mName;
    std::optional<std::string> mOld;
};

TEST(LayoutFile, LivesInTheUsersConfigurationFolder) {
    {
        ScopedEnv xdg("XDG_CONFIG_HOME", "/x/config"), home("HOME", "/home/u");
        EXPECT_EQ(plab::ui::layoutFilePath(), "/x/config/plab/layout.json");
    }
    {
        ScopedEnv xdg("XDG_CONFIG_HOME", "relative"), home("HOME", "/home/u");
        EXPECT_EQ(plab::ui::layoutFilePath(), "/home/u/.config/plab/layout.json") << "a relative one is ignored";
    }
    {
        ScopedEnv xdg("XDG_CONFIG_HOME", std::nullopt), home("HOME", std::nullopt);
        EXPECT_FALSE(plab::ui::layoutFilePath());
    }
}

// The splitters, dragged through Dear ImGui itself with no window or renderer (the mouse fed as a
// platform backend would): dragging a gap moves it with the mouse and sizes the panes beside it.
TEST(PaneSplitters, DraggingAGapSizesThePanesBesideIt) {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(1280, 720);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // the atlas a renderer backend would upload
    plab::ui::EditorState state;
    plab::ui::PanelState panels;
    panels.math.showEye = panels.math.showSection = true;
    const auto frame = [&](float x, float y, bool down) {
        io.MousePos = ImVec2(x, y);
        io.MouseDown[0] = down;
        ImGui::NewFrame();
        plab::ui::drawEditor(state, panels);
        plab::ui::drawMathPanels(state, panels);
        ImGui::Render();
    };
    const auto drag = [&](const Box& gap, float dx, float dy) {
        const float x = gap.x + gap.w / 2, y = gap.y + gap.h / 2;
        frame(x, y, false);
        frame(x, y, true);
        frame(x + dx, y + dy, true);
        frame(x + dx, y + dy, false);
        frame(x + dx, y + dy, false);  // laid out with the new size
    };
    frame(0, 0, false);
    const plab::ui::PaneBoxes before = panels.boxes;
    ASSERT_TRUE(before.sideSplitter && before.bottomSplitter && before.controlsSplitter);
    drag(*before.sideSplitter, -100, 0);
    EXPECT_EQ(panels.layout.sideWidth, 560);
    EXPECT_EQ(panels.boxes.panes[size_t(Pane::Eye)]->w, 560);
    drag(*panels.boxes.bottomSplitter, 0, -40);
    EXPECT_EQ(panels.layout.bottomHeight, 340);
    EXPECT_EQ(panels.boxes.panes[size_t(Pane::Section)]->h, 340);
    drag(*panels.boxes.controlsSplitter, 30, 0);
    EXPECT_EQ(panels.layout.controlsWidth, 370);
    EXPECT_EQ(panels.boxes.controls.w, 370);
    // The viewport followed, its aspect kept, and the document took no edit.
    EXPECT_LT(panels.boxes.viewport.w, before.viewport.w);
    EXPECT_NEAR(panels.boxes.viewport.w / panels.boxes.viewport.h, panels.boxes.scene.w / panels.boxes.scene.h,
                2.0 / panels.boxes.viewport.h);
    EXPECT_EQ(state.viewportSize, glm::ivec2(int(panels.boxes.viewport.w), int(panels.boxes.viewport.h)));
    EXPECT_FALSE(state.dirty);
    ImGui::DestroyContext();
}

// [the editor] -----------------------------------------------------------------------------------
using CommandResult = plab::test::CommandOutput;

// The editor on default.json with its configuration in `config` ("": the prefix's fresh one).
CommandResult editor(const fs::path& config, const std::string& args) {
    const std::string env = config.empty() ? "" : "env XDG_CONFIG_HOME=" + config.string() + " ";
    return plab::test::runCommand(std::string(plab::test::kXvfbRun) + env + PLAB_EXE + " edit " +
                                  plab::test::presetPath("default.json") +
                                  " --window 1280x720 --frames 2 --log-reloads " + args);
}

std::string lineOf(const std::string& log, const std::string& pattern) {
    std::smatch m;
    return std::regex_search(log, m, std::regex(pattern)) ? m.str() : std::string();
}

TEST(EditorLayout, IsRememberedBetweenRuns) {
    const fs::path dir = plab::test::scratchDir("gui", "layout_remembered");
    const fs::path config = dir / "config", file = config / "plab" / "layout.json";
    const CommandResult first = editor(config, "--show eye,cross-section --screenshot " + (dir / "a.png").string());
    ASSERT_EQ(first.status, 0) << first.out;
    EXPECT_NE(first.out.find("layout saved " + file.string()), std::string::npos) << first.out;
    ASSERT_TRUE(fs::exists(file));
    EXPECT_EQ(plab::test::entries(file.parent_path()), std::set<std::string>{"layout.json"}) << "no temporaries left";
    EXPECT_NE(plab::test::readFile(file).find(R"("open": [
    "eye",
    "cross-section"
  ])"), std::string::npos) << plab::test::readFile(file);

    // Read back on the next run: the same panes, the same viewport, nothing to save.
    const CommandResult second = editor(config, "--screenshot " + (dir / "b.png").string());
    ASSERT_EQ(second.status, 0) << second.out;
    EXPECT_NE(second.out.find("layout read " + file.string()), std::string::npos) << second.out;
    EXPECT_EQ(second.out.find("layout saved"), std::string::npos) << second.out;
    const std::string viewport = R"(viewport \d+,\d+ \d+x\d+)", eye = R"(pane eye \d+,\d+ \d+x\d+)",
                      section = R"(pane cross-section \d+,\d+ \d+x\d+)";
    ASSERT_FALSE(lineOf(first.out, eye).empty()) << first.out;
    EXPECT_EQ(lineOf(second.out, viewport), lineOf(first.out, viewport));
    EXPECT_EQ(lineOf(second.out, eye), lineOf(first.out, eye));
    EXPECT_EQ(lineOf(second.out, section), lineOf(first.out, section));

    // A splitter position in the file is the pane's size on screen.
    std::ofstream(file) << R"({"plab_layout": 1, "side_width": 600, "open": ["eye"]})";
    const CommandResult third = editor(config, "--screenshot " + (dir / "c.png").string());
    ASSERT_EQ(third.status, 0) << third.out;
    EXPECT_NE(lineOf(third.out, eye).find(" 600x"), std::string::npos) << third.out;
    EXPECT_TRUE(lineOf(third.out, section).empty()) << third.out;
}

TEST(EditorLayout, ACorruptFileGivesOneLineAndTheDefaultsAndIsLeftAsItIs) {
    const fs::path dir = plab::test::scratchDir("gui", "layout_corrupt");
    const fs::path config = dir / "config", file = config / "plab" / "layout.json";
    fs::create_directories(file.parent_path());
    const std::string corrupt = R"({"plab_layout": 1, "side_width": "wide", "open": ["eye"]})";
    std::ofstream(file) << corrupt;
    const CommandResult bad = editor(config, "--show stats --screenshot " + (dir / "bad.png").string());
    ASSERT_EQ(bad.status, 0) << bad.out;
    const std::regex error("plab edit: " + file.string() +
                           R"(: /side_width: expected a number \(the default layout is used; the file is left as it is\)\n)");
    EXPECT_TRUE(std::regex_search(bad.out, error)) << bad.out;
    EXPECT_EQ(bad.out.find(file.string() + ":", bad.out.find(file.string() + ":") + 1), std::string::npos)
        << "one line:\n" << bad.out;
    EXPECT_EQ(plab::test::readFile(file), corrupt) << "not saved over";
    // The defaults: what a run with no layout file shows for the same panes.
    const CommandResult fresh = editor("", "--show stats --screenshot " + (dir / "fresh.png").string());
    ASSERT_EQ(fresh.status, 0) << fresh.out;
    const std::string viewport = R"(viewport \d+,\d+ \d+x\d+)", stats = R"(pane stats \d+,\d+ \d+x\d+)";
    ASSERT_FALSE(lineOf(fresh.out, stats).empty()) << fresh.out;
    EXPECT_EQ(lineOf(bad.out, viewport), lineOf(fresh.out, viewport));
    EXPECT_EQ(lineOf(bad.out, stats), lineOf(fresh.out, stats));
    EXPECT_TRUE(lineOf(bad.out, R"(pane eye )").empty()) << "nothing of the bad file is used";
}

}  // namespace
