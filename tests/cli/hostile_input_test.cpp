// The plab binary against hostile and careless input, end to end: each case exits with its
// documented code and one line that names the preset, the JSON path and the file at fault, and
// nothing a user wrote is lost (the previous output survives a failed write).
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "png_bytes.h"
#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::test::readFile;
using plab::test::CommandOutput;

CommandOutput run(const std::string& args) { return plab::test::runPlab(args); }
fs::path scratch(const std::string& name) { return plab::test::scratchDir("cli-hostile", name); }

void writeFile(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Exit 2 and exactly one line holding every one of `parts`.
void expectOneLineExit2(const CommandOutput& r, std::initializer_list<std::string> parts) {
    EXPECT_EQ(r.status, 2) << r.out;
    std::string line = r.out;
    while (!line.empty() && line.back() == '\n') line.pop_back();
    EXPECT_EQ(line.find('\n'), std::string::npos) << "one line: " << r.out;
    for (const std::string& p : parts) EXPECT_NE(line.find(p), std::string::npos) << p << " in: " << r.out;
}

TEST(HostileInput, DeeplyNestedPresetIsOneLineNotACrash) {
    const fs::path dir = scratch("deep");
    writeFile(dir / "deep.json", "{\"plab_preset\": 1, \"description\": " + std::string(100000, '[') +
                                     std::string(100000, ']') + "}");
    expectOneLineExit2(run("render " + (dir / "deep.json").string() + " -o " + (dir / "x.png").string()),
                       {(dir / "deep.json").string(), "/description/0/0/0", "nested more than 32 levels deep"});
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(HostileInput, CorruptImageIsOneLineNamingPresetKeyAndFile) {
    const fs::path dir = scratch("corrupt");
    writeFile(dir / "corrupt.png", plab::test::pngBytes(4, 4, "garbage, not zlib"));
    writeFile(dir / "p.json", R"({"plab_preset": 1, "height_map": {"file": "corrupt.png"}})");
    const CommandOutput r = run("render " + (dir / "p.json").string() + " -o " + (dir / "x.png").string());
    expectOneLineExit2(r, {(dir / "p.json").string() + ": /height_map/file: " + (dir / "corrupt.png").string(),
                           "cannot decode image"});
    EXPECT_EQ(r.out.find("libpng error"), std::string::npos) << "the codec printed on its own: " << r.out;
}

TEST(HostileInput, ImageBombIsRefusedFromItsHeader) {
    const fs::path dir = scratch("bomb");
    writeFile(dir / "bomb.png", plab::test::pngBytes(100000, 100000, std::string(64, '\0')));
    writeFile(dir / "p.json", R"({"plab_preset": 1, "albedo": {"file": "bomb.png"}})");
    expectOneLineExit2(run("render " + (dir / "p.json").string() + " -o " + (dir / "x.png").string()),
                       {(dir / "p.json").string() + ": /albedo/file: " + (dir / "bomb.png").string(),
                        "100000 x 100000 pixels"});
}

TEST(HostileInput, APresetPathThatIsAFolderIsOneLine) {
    const fs::path dir = scratch("folder");
    fs::create_directories(dir / "p.json");
    expectOneLineExit2(run("render " + (dir / "p.json").string() + " -o " + (dir / "x.png").string()),
                       {(dir / "p.json").string(), "Is a directory"});
}

TEST(HostileInput, RenderOnAFullDiskFailsAndKeepsThePreviousPicture) {
    const fs::path dir = scratch("full");
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=256k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
    struct Unmount {
        fs::path dir;
        ~Unmount() { ::umount2(dir.c_str(), MNT_DETACH); }
    } unmount{dir};
    const std::string preset = plab::test::presetPath("default.json");
    const fs::path out = dir / "out.png";
    const CommandOutput first = run("render " + preset + " -o " + out.string() + " --size 64x64");
    ASSERT_EQ(first.status, 0) << first.out;
    const std::string previous = readFile(out);
    {
        std::ofstream fill(dir / "filler", std::ios::binary);
        const std::string block(4096, 'f');
        while (fill.write(block.data(), std::streamsize(block.size()))) {
        }
    }
    const CommandOutput r = run("render " + preset + " -o " + out.string() + " --size 256x256");
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find(out.string() + ": cannot write: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(readFile(out), previous);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 2);  // out.png and the filler: no temporary left
}

TEST(HostileInput, AKilledRendersTemporaryIsRemovedByTheNextRender) {
    const fs::path dir = scratch("stale");
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ASSERT_GT(child, 0);
    ::waitpid(child, nullptr, 0);  // a pid no process has now
    const std::string stale = ".out.png.plab-tmp-" + std::to_string(child) + "-0";
    const std::string legacy = ".out.tmp-" + std::to_string(child) + ".png";
    writeFile(dir / stale, "partial");
    writeFile(dir / legacy, "partial");
    const CommandOutput r =
        run("render " + plab::test::presetPath("default.json") + " -o " + (dir / "out.png").string() + " --size 32x32");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_FALSE(fs::exists(dir / stale));
    EXPECT_FALSE(fs::exists(dir / legacy));
    EXPECT_TRUE(fs::exists(dir / "out.png"));
}

}  // namespace
