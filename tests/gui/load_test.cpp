// The editor under load (issue: faults and hostile input): 10000 random edits as the controls make
// them (ui::RandomEditor), each through the editor's own change path, in a real window under Xvfb.
// What it checks: no crash; in the frame drawn after every 20th edit (500 of the 10000 edited
// states; the 19 between are applied but not drawn), no value out of place in any target (colour
// and depth finite in [0, 1]; on covered pixels uv, To, E and steps finite, steps and the counted
// fetches and iterations finite and >= 0); and resident memory flat over the second half (with
// unbounded structure and program caches it grew 150 MB there, and from 300 MB to 1 GB overall;
// bounded, it moves by a few MB).
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include "test_paths.h"

namespace {

TEST(EditorLoad, TenThousandRandomEditsKeepEveryTargetFiniteAndMemoryFlat) {
    const plab::test::CommandOutput r = plab::test::runCommand(
        std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + plab::test::presetPath("default.json") +
        " --window 480x320 --random-edits 10000 --seed 20261215");
    ASSERT_EQ(r.status, 0) << r.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        r.out, m, std::regex(R"(random edits 10000 frames 500 non_finite (\d+).* rss_kb first (\d+) middle (\d+) last (\d+))")))
        << r.out;
    EXPECT_EQ(std::stoll(m[1]), 0) << r.out;
    const long long middle = std::stoll(m[3]), last = std::stoll(m[4]);
    std::printf("[load] %s", r.out.substr(size_t(m.position(0))).c_str());
    EXPECT_LT(last - middle, 32 * 1024) << "resident memory grew over the second half: " << r.out;
}

}  // namespace

// Undo for the whole document, end to end: 1200 random edits in 60 batches, each settling into one
// step of the history (ui/document_history.h) through the editor's own frame; then every step
// undone as Ctrl+Z does (ui::undoLast, the changes through the renderer, a frame each): the
// document is the opened preset's text again and not dirty; then every step redone: the edited
// document again; every frame's targets finite throughout.
namespace {
TEST(EditorLoad, UndoingEveryStepOfRandomEditsReturnsToTheOpenedDocumentAndRedoToTheEdited) {
    const plab::test::CommandOutput r = plab::test::runCommand(
        std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + plab::test::presetPath("default.json") +
        " --window 480x320 --random-edits 1200 --seed 7 --undo-all");
    ASSERT_EQ(r.status, 0) << r.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        r.out, m, std::regex(R"(undo all: undone (\d+) opened (\d) dirty (\d) redone (\d+) edited (\d) non_finite (\d+))")))
        << r.out;
    EXPECT_EQ(std::stoi(m[1]), 60) << "one step per batch of 20 edits: " << r.out;
    EXPECT_EQ(m[2], "1") << r.out;
    EXPECT_EQ(m[3], "0") << r.out;
    EXPECT_EQ(std::stoi(m[4]), 60) << r.out;
    EXPECT_EQ(m[5], "1") << r.out;
    EXPECT_EQ(std::stoll(m[6]), 0) << r.out;
}
}  // namespace
