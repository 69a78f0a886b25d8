// Every file plab writes goes through writeFileAtomically (io/atomic_file.h): these tests break
// the writes on purpose (a full disk, a read-only file system, a folder in the way, a process
// killed mid-write) and check that the previous file is untouched, that no temporary is left,
// and that the error names the file. Full-disk and read-only cases mount a small tmpfs, which
// needs root and a kernel that allows it; elsewhere they skip and say so.
#include <csignal>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/image.h"
#include "core/preset.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/plot.h"
#include "io/preset_io.h"
#include "test_paths.h"

namespace plab {
namespace {
namespace fs = std::filesystem;
using plab::test::entries;
using plab::test::readFile;

template <class F>
std::string writeErrorOf(F&& f) {
    try {
        f();
    } catch (const WriteError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no WriteError thrown";
    return "";
}

// A tmpfs of `kib` KiB at a fresh folder, unmounted when the test ends.
class SmallFileSystem {
public:
    SmallFileSystem(const std::string& name, int kib) : mDir(test::scratchDir("atomic_file", name)) {
        const std::string options = "size=" + std::to_string(kib) + "k";
        mMounted = ::mount("tmpfs", mDir.c_str(), "tmpfs", 0, options.c_str()) == 0;
        if (!mMounted) mWhy = std::string("cannot mount a tmpfs here: ") + std::strerror(errno);
    }
    ~SmallFileSystem() {
        if (mMounted) ::umount2(mDir.c_str(), MNT_DETACH);
    }
    bool mounted() const { return mMounted; }
    const std::string& why() const { return mWhy; }
    const fs::path& dir() const { return mDir; }
    // Fills what is left with one file, so the next write of any size fails with ENOSPC.
    void fill() const {
        std::ofstream out(mDir / "filler", std::ios::binary);
        const std::string block(4096, 'f');
        while (out.write(block.data(), std::streamsize(block.size()))) {
        }
    }
    bool remountReadOnly() const {
        return ::mount("tmpfs", mDir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    }

private:
    fs::path mDir;
    bool mMounted = false;
    std::string mWhy;
};

Image testImage(int w, int h, float seed) {
    Image image(w, h, 3);
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float((i * 7919 + size_t(seed * 1000)) % 256) / 255.0f;
    return image;
}

TEST(AtomicWrite, ReplacesByRenameKeepsPermissionsAndLeavesNoTemporary) {
    const fs::path dir = test::scratchDir("atomic_file", "replace");
    const fs::path file = dir / "a.txt";
    writeFileAtomically(file.string(), "old");
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    fs::create_hard_link(file, dir / "old-link");
    writeFileAtomically(file.string(), "new text");
    EXPECT_EQ(readFile(file), "new text");
    EXPECT_EQ(readFile(dir / "old-link"), "old");  // a new file was renamed over, not rewritten in place
    EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    EXPECT_EQ(entries(dir), (std::set<std::string>{"a.txt", "old-link"}));
}

TEST(AtomicWrite, ATargetThatIsAFolderIsRefusedAndKept) {
    const fs::path dir = test::scratchDir("atomic_file", "folder");
    fs::create_directories(dir / "out.png" / "inside");
    const std::string message = writeErrorOf([&] { writeFileAtomically((dir / "out.png").string(), "x"); });
    EXPECT_EQ(message, (dir / "out.png").string() + ": cannot write: cannot replace the file: Is a directory");
    EXPECT_TRUE(fs::is_directory(dir / "out.png" / "inside"));
    EXPECT_EQ(entries(dir), std::set<std::string>{"out.png"});
}

TEST(AtomicWrite, RemovesTemporariesOfDeadProcessesOnly) {
    const fs::path dir = test::scratchDir("atomic_file", "stale");
    const fs::path target = dir / "out.png";
    // A pid that is not running: a child that has exited and been reaped.
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ASSERT_GT(child, 0);
    ::waitpid(child, nullptr, 0);
    const std::string dead = std::to_string(child), live = std::to_string(::getppid());
    for (const std::string& name : std::vector<std::string>{".out.png.plab-tmp-" + dead + "-3", ".out.tmp-" + dead + ".png",  // ours, and the old image writer's
          ".out.png.plab-tmp-" + live + "-0", ".other.png.plab-tmp-" + dead + "-0", ".out.png.plab-tmp-x-1"})
        std::ofstream(dir / name) << "partial";
    writeFileAtomically(target.string(), "complete");
    EXPECT_EQ(entries(dir), (std::set<std::string>{"out.png", ".out.png.plab-tmp-" + live + "-0",
                                                   ".other.png.plab-tmp-" + dead + "-0", ".out.png.plab-tmp-x-1"}));
    EXPECT_EQ(readFile(target), "complete");
}

TEST(AtomicWrite, AProcessKilledAtAnyMomentLeavesTheOldOrTheNewFileWhole) {
    // 200 writers killed (SIGKILL) at random moments: a quarter before they start (the file must
    // still be `a`), a quarter within a few ms of starting (before or after their first
    // rename, as scheduled), half a random moment after they said their first write was done
    // (mid-way through a later one: the file must be `b`). The file is always `a` or `b`, whole.
    // In a tmpfs where one can be mounted (the rename is as atomic there) and with 64 KiB files: 3.3 s
    // instead of 7.2 s on disk with 1 MiB ones. Still sharp: a writer that truncates and writes the
    // file in place leaves "neither file" by round 7.
    SmallFileSystem memory("killed", 64 * 1024);
    const fs::path dir = memory.mounted() ? memory.dir() : test::scratchDir("atomic_file", "killed-disk");
    const fs::path target = dir / "big.bin";
    const std::string a(1 << 16, 'a'), b(1 << 16, 'b');
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> delayUs(0, 4000);
    int sawOld = 0, sawNew = 0;
    for (int i = 0; i < 200; ++i) {
        writeFileAtomically(target.string(), a);  // also removes what the last killed writer left
        const bool afterFirst = i % 2 == 1;
        // Every fourth round the child is killed before it starts writing: it waits for a byte
        // on `go` that never comes, so the old file must be there (a kill "at once" can land
        // before or after the child's first rename, as the scheduler decides).
        const bool beforeStart = i % 4 == 0;
        int done[2], go[2];
        ASSERT_EQ(::pipe(done), 0);
        ASSERT_EQ(::pipe(go), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {  // writes `b` over and over until killed
            ::close(done[0]);
            ::close(go[1]);
            char start = 0;
            if (beforeStart) (void)!::read(go[0], &start, 1);
            try {
                writeFileAtomically(target.string(), b);
                (void)!::write(done[1], "1", 1);
                for (;;) writeFileAtomically(target.string(), b);
            } catch (...) {
                ::_exit(1);
            }
        }
        ::close(done[1]);
        ::close(go[0]);
        char c = 0;
        if (afterFirst) {
            ASSERT_EQ(::read(done[0], &c, 1), 1);
        }
        const int delay = i % 4 == 0 ? 0 : delayUs(rng);
        if (delay > 0) ::usleep(useconds_t(delay));
        ::kill(child, SIGKILL);
        ::waitpid(child, nullptr, 0);
        ::close(done[0]);
        ::close(go[1]);
        const std::string now = readFile(target);
        ASSERT_TRUE(now == a || now == b) << "round " << i << ": " << now.size() << " bytes, neither file";
        if (afterFirst) {
            ASSERT_EQ(now, b) << "round " << i;
        }
        if (beforeStart) {
            ASSERT_EQ(now, a) << "round " << i << ": killed before it wrote, yet the file changed";
        }
        ++(now == a ? sawOld : sawNew);
    }
    writeFileAtomically(target.string(), a);
    EXPECT_EQ(entries(dir), std::set<std::string>{"big.bin"});  // every killed writer's temporary removed
    RecordProperty("old_file_after_kill", sawOld);
    RecordProperty("new_file_after_kill", sawNew);
}

// Each writer plab has, on a full disk: the error names the file, the old bytes stay, no temporary.
struct Writer {
    const char* name;
    const char* file;
    std::function<void(const std::string&)> write;
};

TEST(AtomicWrite, OnAFullDiskEveryWriterFailsAndKeepsTheOldFile) {
    SmallFileSystem fsys("full", 256);
    if (!fsys.mounted()) GTEST_SKIP() << fsys.why();
    PlotSpec plot;
    plot.width = 320;
    plot.height = 200;
    plot.title = "t";
    plot.series.push_back({"s", {{1.0, 1.0}, {2.0, 2.0}}, {0.2f, 0.4f, 0.8f}, false});
    const std::vector<Writer> writers = {
        {"bytes", "out.json", [](const std::string& p) { writeFileAtomically(p, std::string(64 << 10, 'j')); }},
        {"png", "out.png", [](const std::string& p) { writePng8(testImage(128, 128, 2.0f), p); }},
        {"exr", "out.exr", [](const std::string& p) { writeImage(testImage(64, 64, 3.0f), p); }},
        {"preset", "p.json", [](const std::string& p) { savePreset(Preset{}, p); }},
        {"plot", "plot.png", [&](const std::string& p) { writePlot(plot, p); }},
    };
    // Old files first, while there is room.
    std::vector<std::string> old;
    for (const Writer& w : writers) {
        const std::string path = (fsys.dir() / w.file).string();
        writeFileAtomically(path, std::string("previous ") + w.name);
        old.push_back(readFile(path));
    }
    fsys.fill();
    for (size_t k = 0; k < writers.size(); ++k) {
        SCOPED_TRACE(writers[k].name);
        const std::string path = (fsys.dir() / writers[k].file).string();
        const std::string message = writeErrorOf([&] { writers[k].write(path); });
        EXPECT_EQ(message.rfind(path + ": cannot write: ", 0), 0u) << message;
        EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
        EXPECT_EQ(readFile(path), old[k]);
    }
    std::set<std::string> expected{"filler"};
    for (const Writer& w : writers) expected.insert(w.file);
    EXPECT_EQ(entries(fsys.dir()), expected);
}

TEST(AtomicWrite, OnAReadOnlyFileSystemFailsAndKeepsTheOldFile) {
    SmallFileSystem fsys("readonly", 256);
    if (!fsys.mounted()) GTEST_SKIP() << fsys.why();
    const std::string path = (fsys.dir() / "p.json").string();
    writeFileAtomically(path, "old");
    ASSERT_TRUE(fsys.remountReadOnly());
    const std::string message = writeErrorOf([&] { savePreset(Preset{}, path); });
    EXPECT_EQ(message.rfind(path + ": cannot write: cannot create a temporary file in ", 0), 0u) << message;
    EXPECT_NE(message.find("Read-only file system"), std::string::npos) << message;
    EXPECT_EQ(readFile(path), "old");
}

}  // namespace
}  // namespace plab
