// The shader editor's logic without a window: atomic saves (the file is replaced by a rename, a
// failed save leaves it intact), the buffer following the disk only while it has no unsaved edits,
// conflict resolution, line arithmetic, and build messages mapped onto the open file's lines.
#include "ui/shader_editor.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::ui::DiskEvent;
using plab::ui::ShaderDocument;

fs::path scratch(const std::string& name) { return plab::test::scratchDir("shader_editor", name); }
std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}
void writeText(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}
ino_t inodeOf(const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

TEST(ShaderEditorFiles, AtomicWriteReplacesTheFileByRenameAndLeavesNoTemporary) {
    const fs::path dir = scratch("atomic");
    const fs::path file = dir / "a.frag";
    writeText(file, "old\n");
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    const ino_t before = inodeOf(file);
    ASSERT_EQ(plab::ui::writeFileAtomic(file.string(), "new text\n"), "");
    EXPECT_EQ(readText(file), "new text\n");
    EXPECT_NE(inodeOf(file), before);  // a new file renamed over the old one, not written in place
    EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(ShaderEditorFiles, AFailedSaveLeavesTheFileAndReportsWhy) {
    const fs::path dir = scratch("failed");
    const fs::path file = dir / "missing_dir" / "a.frag";  // its directory does not exist
    const std::string error = plab::ui::writeFileAtomic(file.string(), "x");
    EXPECT_NE(error, "");
    EXPECT_FALSE(fs::exists(file));
}

TEST(ShaderDocument, FollowsTheDiskWhileCleanAndKeepsUnsavedEditsOtherwise) {
    const fs::path dir = scratch("follow");
    const fs::path file = dir / "a.frag";
    writeText(file, "one\ntwo\n");
    ShaderDocument doc;
    ASSERT_EQ(doc.open(file.string()), "");
    EXPECT_FALSE(doc.dirty());

    writeText(file, "one\ntwo\nthree\n");  // clean buffer: it follows
    EXPECT_EQ(doc.diskChanged(), DiskEvent::Followed);
    EXPECT_EQ(doc.text(), "one\ntwo\nthree\n");
    EXPECT_FALSE(doc.dirty());
    EXPECT_EQ(doc.diskChanged(), DiskEvent::None);  // a touch: nothing new

    EXPECT_EQ(doc.appendLine("mine"), 4);
    EXPECT_TRUE(doc.dirty());
    writeText(file, "theirs\n");  // unsaved edits: kept, the disk's text waits
    EXPECT_EQ(doc.diskChanged(), DiskEvent::KeptBuffer);
    EXPECT_EQ(doc.text(), "one\ntwo\nthree\nmine\n");
    ASSERT_TRUE(doc.conflict());
    EXPECT_EQ(*doc.conflict(), "theirs\n");
    EXPECT_EQ(readText(file), "theirs\n");  // nothing written behind the user's back
}

TEST(ShaderDocument, ConflictResolutions) {
    const fs::path dir = scratch("conflict");
    const fs::path file = dir / "a.frag";
    struct Case {
        const char* name;
        int resolution;  // 0 reload from disk, 1 keep mine, 2 save
        std::string text, disk;
        bool dirty;
    };
    const Case cases[] = {
        {"reload from disk", 0, "theirs\n", "theirs\n", false},
        {"keep mine", 1, "base\nmine\n", "theirs\n", true},
        {"save", 2, "base\nmine\n", "base\nmine\n", false},
    };
    for (const Case& c : cases) {
        writeText(file, "base\n");
        ShaderDocument doc;
        ASSERT_EQ(doc.open(file.string()), "") << c.name;
        doc.appendLine("mine");
        writeText(file, "theirs\n");
        ASSERT_EQ(doc.diskChanged(), DiskEvent::KeptBuffer) << c.name;
        if (c.resolution == 0) doc.reloadFromDisk();
        if (c.resolution == 1) doc.keepMine();
        if (c.resolution == 2) {
            ASSERT_EQ(doc.save(), "") << c.name;
        }
        EXPECT_FALSE(doc.conflict()) << c.name;
        EXPECT_EQ(doc.text(), c.text) << c.name;
        EXPECT_EQ(readText(file), c.disk) << c.name;
        EXPECT_EQ(doc.dirty(), c.dirty) << c.name;
        // Kept edits stay kept when the same disk text is reported again.
        if (c.resolution == 1) {
            EXPECT_EQ(doc.diskChanged(), DiskEvent::None) << c.name;
        }
    }
}

TEST(ShaderDocument, OwnSaveSeenByTheWatcherIsNotAConflict) {
    const fs::path dir = scratch("own_save");
    const fs::path file = dir / "a.frag";
    writeText(file, "a");  // no trailing newline: one is added before the new line
    ShaderDocument doc;
    ASSERT_EQ(doc.open(file.string()), "");
    EXPECT_EQ(doc.appendLine("b"), 2);
    ASSERT_EQ(doc.save(), "");
    EXPECT_EQ(readText(file), "a\nb\n");
    EXPECT_EQ(doc.diskChanged(), DiskEvent::None);  // the save made the disk text the base
    doc.appendLine("c");
    writeText(file, "a\nb\nc\n");  // the same edit made elsewhere: no conflict, now clean
    EXPECT_EQ(doc.diskChanged(), DiskEvent::SameAsBuffer);
    EXPECT_FALSE(doc.dirty());
    fs::remove(file);
    EXPECT_EQ(doc.diskChanged(), DiskEvent::Unreadable);
    EXPECT_EQ(doc.text(), "a\nb\nc\n");
}

TEST(ShaderEditorText, LineArithmetic) {
    const std::string t = "ab\ncd\n\nef";
    EXPECT_EQ(plab::ui::lineCount(""), 1);
    EXPECT_EQ(plab::ui::lineCount(t), 4);
    EXPECT_EQ(plab::ui::lineStartOffset(t, 1), 0u);
    EXPECT_EQ(plab::ui::lineStartOffset(t, 2), 3u);
    EXPECT_EQ(plab::ui::lineStartOffset(t, 4), 7u);
    EXPECT_EQ(plab::ui::lineStartOffset(t, 99), 7u);  // clamped to the last line
    EXPECT_EQ(plab::ui::lineOfOffset(t, 0), 1);
    EXPECT_EQ(plab::ui::lineOfOffset(t, 3), 2);
    EXPECT_EQ(plab::ui::lineOfOffset(t, 6), 3);
    EXPECT_EQ(plab::ui::lineOfOffset(t, 1000), 4);
}

TEST(ShaderEditorMarkers, OnlyMessagesNamingTheOpenFileSortedByLine) {
    const fs::path dir = scratch("markers");
    fs::create_directories(dir / "techniques");
    writeText(dir / "parallax.frag", "x\n");
    writeText(dir / "techniques" / "pom.glsl", "y\n");
    const std::vector<plab::ui::LogMessage> messages = {
        {"techniques/pom.glsl", 7, "error", "in the include"},
        {"parallax.frag", 12, "warning", "unused"},
        {"parallax.frag", 3, "error", "syntax error"},
        {"", 0, "error", "no file"},
        {(dir / "parallax.frag").string(), 5, "error", "absolute path"},
    };
    const auto markers = plab::ui::markersFor(messages, dir.string(), (dir / "parallax.frag").string());
    ASSERT_EQ(markers.size(), 3u);
    EXPECT_EQ(markers[0].line, 3);
    EXPECT_TRUE(markers[0].error);
    EXPECT_EQ(markers[1].line, 5);
    EXPECT_EQ(markers[2].line, 12);
    EXPECT_FALSE(markers[2].error);
    const auto inInclude =
        plab::ui::markersFor(messages, dir.string(), (dir / "techniques" / "pom.glsl").string());
    ASSERT_EQ(inInclude.size(), 1u);
    EXPECT_EQ(inInclude[0].text, "in the include");

    // --edit-shader names: relative to the shader directory, or absolute; others match nothing.
    const std::vector<std::string> files = {(dir / "parallax.frag").string(),
                                            (dir / "techniques" / "pom.glsl").string()};
    EXPECT_EQ(plab::ui::matchShaderFile("techniques/pom.glsl", files, dir.string()), files[1]);
    EXPECT_EQ(plab::ui::matchShaderFile(files[0], files, dir.string()), files[0]);
    EXPECT_EQ(plab::ui::matchShaderFile("nope.frag", files, dir.string()), "");
    EXPECT_EQ(plab::ui::shaderLabel(files[1], dir.string()), "techniques/pom.glsl");
    EXPECT_EQ(plab::ui::shaderLabel("/elsewhere/x.frag", dir.string()), "/elsewhere/x.frag");
}

}  // namespace
