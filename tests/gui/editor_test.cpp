// The real editor under Xvfb (`xvfb-run`, a real X display): scripted frames and screenshots
// (scene in the viewport as `plab render` draws it, panels beside it), no redraws while idle, and
// hot reload (write-and-rename, in place, broken, fixed, a burst of 100 saves, a shader whose frame
// never finishes refused after its trial) seen in the pixels;
// the in-app shader editor's save path, its error marker (in the pixels) and its unsaved buffer.
// Without xvfb-run these tests fail: scripts/deps.sh installs xvfb and xauth.
#include <array>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "io/image_io.h"
#include "run_command.h"
#include "shader_copies.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;


bool haveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

using CommandResult = plab::test::CommandOutput;

CommandResult runShell(const std::string& cmd) { return plab::test::runCommand(cmd); }

fs::path scratch(const std::string& name) { return plab::test::scratchDir("gui", name); }

std::string preset(const char* name) { return plab::test::presetPath(name); }

struct Rect {
    int x = 0, y = 0, w = 0, h = 0;
};
// From the editor's "screenshot PATH WxH viewport X,Y WxH" line.
std::optional<Rect> viewportOf(const std::string& log) {
    static const std::regex re(R"(viewport (\d+),(\d+) (\d+)x(\d+))");
    std::smatch m;
    if (!std::regex_search(log, m, re)) return std::nullopt;
    return Rect{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
}

plab::Image crop(const plab::Image& im, Rect r) {
    plab::Image out(r.w, r.h, 3);
    for (int y = 0; y < r.h; ++y)
        for (int x = 0; x < r.w; ++x)
            for (int c = 0; c < 3; ++c) out.at(x, y, c) = im.at(r.x + x, r.y + y, c);
    return out;
}

double meanAbsDiff(const plab::Image& a, const plab::Image& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
    return sum / double(a.pixels.size());
}

double channelSpread(const plab::Image& im) {  // max - min over every channel value
    const auto [lo, hi] = std::minmax_element(im.pixels.begin(), im.pixels.end());
    return double(*hi - *lo);
}

TEST(Editor, XvfbIsInstalled) { ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh (xvfb, xauth)"; }

TEST(Editor, ScreenshotHoldsTheRenderedSceneAndThePanels) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("screenshot");
    const std::string shot = (dir / "editor.png").string();
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + preset("default.json") +
                                     " --window 1280x720 --frames 4 --log-reloads --screenshot " + shot);
    ASSERT_EQ(r.status, 0) << r.out;
    ASSERT_TRUE(fs::exists(shot)) << r.out;
    const plab::Image im = plab::readImage(shot);
    EXPECT_EQ(im.width, 1280);
    EXPECT_EQ(im.height, 720);
    const auto vp = viewportOf(r.out);
    ASSERT_TRUE(vp) << r.out;
    ASSERT_GT(vp->x, 0);  // the panels are left of the viewport
    ASSERT_LE(vp->x + vp->w, im.width);
    ASSERT_LE(vp->y + vp->h, im.height);

    // The viewport is what `plab render` draws for the same preset at the viewport's size.
    const std::string ref = (dir / "render.png").string();
    const CommandResult render = runShell(std::string(PLAB_EXE) + " render " + preset("default.json") + " -o " +
                                          ref + " --size " + std::to_string(vp->w) + "x" + std::to_string(vp->h));
    ASSERT_EQ(render.status, 0) << render.out;
    const plab::Image scene = plab::readImage(ref);
    const plab::Image view = crop(im, *vp);
    const plab::ImageComparison cmp = plab::compareImages(view, plab::readImage(ref), 0.02);
    EXPECT_FALSE(cmp.sizeMismatch);
    EXPECT_LE(cmp.failFraction, 0.001) << "viewport differs from plab render: mean " << cmp.meanError;
    EXPECT_GT(channelSpread(view), 0.3);  // not a uniform background

    // The panels: not the scene (compare the same columns of the headless render), and not blank.
    const Rect panel{0, vp->y, std::min(vp->x, scene.width), std::min(vp->h, scene.height)};
    const plab::Image panels = crop(im, panel);
    EXPECT_GT(meanAbsDiff(panels, crop(scene, {0, 0, panel.w, panel.h})), 0.03);
    EXPECT_GT(channelSpread(panels), 0.3);  // text and widgets
}

// Orbiting (--spin) and then letting go: the saved preset renders headlessly as the editor's last,
// settled frame showed it. With a frame budget no heavy frame can meet (5 ms: maxmip on pillars at
// this size takes tens of ms on any machine), the spin frames are rendered at a reduced resolution
// (the log's reduced_frames and min_scale), and once the view settles the full-resolution frame is
// still plab render's picture. Behaviour only: no frame time is asserted.
struct SpinCase {
    const char* name;
    const char* preset;
    const char* budget;  // --frame-budget, "" = the default
    bool mustReduce;
};
const SpinCase kSpinCases[] = {
    {"steep_default_budget", "steep_pillars.json", "", false},
    {"maxmip_reduced", "maxmip_pillars.json", "5", true},
};

TEST(Editor, ASavedPresetRendersHeadlesslyAsTheEditorShowedIt) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    for (const SpinCase& c : kSpinCases) {
        SCOPED_TRACE(c.name);
        const fs::path dir = scratch(std::string("save-") + c.name);
        const std::string shot = (dir / "editor.png").string(), saved = (dir / "saved.json").string();
        // --spin turns the camera every frame, so the saved camera is not the opened one.
        std::string cmd = std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + preset(c.preset) +
                          " --window 900x600 --frames 6 --spin --log-reloads --screenshot " + shot + " --save-as " + saved;
        if (*c.budget) cmd.append(" --frame-budget ").append(c.budget);
        const CommandResult r = runShell(cmd);
        ASSERT_EQ(r.status, 0) << r.out;
        ASSERT_NE(r.out.find("saved " + saved), std::string::npos) << r.out;
        if (c.mustReduce) {
            static const std::regex re(R"(reduced_frames=(\d+) min_scale=([0-9.]+))");
            std::smatch m;
            ASSERT_TRUE(std::regex_search(r.out, m, re)) << r.out;
            EXPECT_GT(std::stoi(m[1]), 0) << r.out;
            EXPECT_LT(std::stod(m[2]), 1.0) << r.out;
            EXPECT_NE(r.out.find("settled: full resolution"), std::string::npos) << r.out;
        }
        const auto vp = viewportOf(r.out);
        ASSERT_TRUE(vp) << r.out;
        const std::string ref = (dir / "render.png").string();
        const CommandResult render = runShell(std::string(PLAB_EXE) + " render " + saved + " -o " + ref + " --size " +
                                              std::to_string(vp->w) + "x" + std::to_string(vp->h));
        ASSERT_EQ(render.status, 0) << render.out;
        const plab::ImageComparison cmp =
            plab::compareImages(crop(plab::readImage(shot), *vp), plab::readImage(ref), 0.02);
        EXPECT_FALSE(cmp.sizeMismatch);
        EXPECT_LE(cmp.failFraction, 0.001) << "mean " << cmp.meanError;
        // And the camera did move: the opened preset draws a different picture.
        const std::string opened = (dir / "opened.png").string();
        ASSERT_EQ(runShell(std::string(PLAB_EXE) + " render " + preset(c.preset) + " -o " + opened + " --size " +
                           std::to_string(vp->w) + "x" + std::to_string(vp->h))
                      .status,
                  0);
        EXPECT_GT(plab::compareImages(plab::readImage(opened), plab::readImage(ref), 0.02).failFraction, 0.01);
    }
}

TEST(Editor, DrawsNothingWhileIdle) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + preset("default.json") + " --idle-test 2");
    ASSERT_EQ(r.status, 0) << r.out;
    std::smatch m;
    static const std::regex re(R"(frames drawn: (\d+))");
    ASSERT_TRUE(std::regex_search(r.out, m, re)) << r.out;
    // A loop that redraws without a cause would draw dozens to thousands of frames in 2 s; an
    // event-driven one draws none (a stray X event may cost a few).
    EXPECT_LE(std::stoi(m[1]), 3) << r.out;
}

// A running editor whose stdout (the --log-reloads lines) is read line by line.
class LiveEditor {
public:
    LiveEditor(const fs::path& shaders, const fs::path& shot, const std::string& extraArgs = "") {
        // `timeout` bounds a hung editor: reads then hit end of file and the test fails.
        const std::string cmd = "timeout 300 " + std::string(plab::test::kXvfbRun) + PLAB_EXE + " --shaders " + shaders.string() +
                                " edit " + preset("default.json") + " --log-reloads --screenshot " +
                                shot.string() + " " + extraArgs + " 2>&1";
        mPipe = popen(cmd.c_str(), "r");
    }
    ~LiveEditor() { close(); }
    // Next line containing `what`, or "" at end of output.
    std::string waitFor(const std::string& what) {
        std::array<char, 4096> buf{};
        while (mPipe && fgets(buf.data(), int(buf.size()), mPipe)) {
            const std::string line = buf.data();
            mLog += line;
            static const std::regex pidRe(R"(pid=(\d+))");
            std::smatch m;
            if (mPid == 0 && std::regex_search(line, m, pidRe)) mPid = std::stoi(m[1]);
            if (line.find(what) != std::string::npos) return line;
        }
        return "";
    }
    // SIGTERM, then the exit status (0 = it was still running and left cleanly).
    int close() {
        if (!mPipe) return mStatus;
        if (mPid > 0) ::kill(mPid, SIGTERM);
        std::array<char, 4096> buf{};
        while (fgets(buf.data(), int(buf.size()), mPipe)) mLog += buf.data();
        const int status = pclose(mPipe);
        mPipe = nullptr;
        mStatus = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return mStatus;
    }
    const std::string& log() const { return mLog; }

private:
    FILE* mPipe = nullptr;
    int mPid = 0;
    int mStatus = -1;
    std::string mLog;
};

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

void writeAndRename(const fs::path& p, const std::string& text) {
    writeText(p.string() + ".tmp", text);
    fs::rename(p.string() + ".tmp", p);
}

const char* const kShadeLine = "oColor = vec4(plabLinearToSrgb(color), 1.0f);";

// parallax.frag with its output replaced by a constant colour.
std::string solid(const std::string& frag, float r, float g, float b) {
    std::string out = frag;
    const size_t at = out.find(kShadeLine);
    char line[128];
    std::snprintf(line, sizeof line, "oColor = vec4(%.4ff, %.4ff, %.4ff, 1.0f);", r, g, b);
    out.replace(at, std::strlen(kShadeLine), line);
    return out;
}

// The colour at the centre of the viewport in the editor's latest screenshot (the viewport as that
// screenshot logged it: it shrinks while the shader log's pane is open).
std::array<float, 3> centreColour(const fs::path& shot, const std::string& log) {
    const plab::Image im = plab::readImage(shot.string());
    const size_t last = log.rfind("screenshot ");
    const auto vp = viewportOf(last == std::string::npos ? log : log.substr(last));
    if (!vp) return {-1, -1, -1};
    const int x = vp->x + vp->w / 2, y = vp->y + vp->h / 2;
    return {im.at(x, y, 0), im.at(x, y, 1), im.at(x, y, 2)};
}

bool near(std::array<float, 3> c, float r, float g, float b) {
    return std::abs(c[0] - r) < 0.02f && std::abs(c[1] - g) < 0.02f && std::abs(c[2] - b) < 0.02f;
}

TEST(Editor, HotReloadsKeepsTheLastGoodProgramAndReportsTheErrorLine) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("reload");
    const fs::path shaders = dir / "shaders", shot = dir / "shot.png";
    fs::copy(fs::path(PLAB_SOURCE_DIR) / "shaders", shaders, fs::copy_options::recursive);
    const fs::path frag = shaders / "parallax.frag";
    const std::string original = readText(frag);
    ASSERT_NE(original.find(kShadeLine), std::string::npos) << "parallax.frag changed: update this test";

    LiveEditor editor(shaders, shot);
    ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();

    writeAndRename(frag, solid(original, 1.0f, 0.0f, 1.0f));  // magenta, by write-and-rename
    ASSERT_NE(editor.waitFor("reload ok"), "") << editor.log();
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();

    // Broken, in place, at a known line: the error names it and magenta keeps drawing.
    std::string broken = solid(original, 1.0f, 0.0f, 1.0f);
    const size_t main = broken.find("void main() {");
    const int mainLine = int(std::count(broken.begin(), broken.begin() + ptrdiff_t(main), '\n')) + 1;
    broken.insert(broken.find('\n', main) + 1, "    this is not glsl;\n");
    writeText(frag, broken);
    ASSERT_NE(editor.waitFor("reload failed"), "") << editor.log();
    const std::string error = editor.waitFor("reload error");
    EXPECT_NE(error.find("parallax.frag:" + std::to_string(mainLine + 1) + ": error"), std::string::npos)
        << error << editor.log();
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();

    writeText(frag, solid(original, 0.0f, 1.0f, 1.0f));  // fixed, in place: cyan
    ASSERT_NE(editor.waitFor("reload ok"), "") << editor.log();
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 0.0f, 1.0f, 1.0f)) << editor.log();

    // 100 saves within about a second end with the last one on screen.
    for (int i = 0; i < 100; ++i) {
        writeAndRename(frag, solid(original, float(i) / 99.0f, 0.5f, 0.0f));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    bool last = false;
    while (!last && editor.waitFor("reload ok") != "")
        last = near(centreColour(shot, editor.log()), 1.0f, 0.5f, 0.0f);
    EXPECT_TRUE(last) << editor.log();
    EXPECT_EQ(editor.close(), 0) << editor.log();
}

// A saved shader whose frame never finishes (the march's loop made endless) is tried in a child
// process and refused at its file when that frame misses the limit: the editor keeps drawing the
// last good program (magenta) and answers the next save, which replaces it as before. The trial's
// child is gone afterwards.
void refusesAShaderThatNeverFinishes(const std::string& trial) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("endless_" + trial);
    const fs::path shaders = plab::test::copyShaders(dir / "shaders"), shot = dir / "shot.png";
    const fs::path frag = shaders / "parallax.frag", march = shaders / "techniques" / "march.glsl";
    const std::string original = readText(frag), marchText = readText(march);

    LiveEditor editor(shaders, shot, "--frame-limit 2 --trial " + trial);
    ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();
    writeAndRename(frag, solid(original, 1.0f, 0.0f, 1.0f));
    ASSERT_NE(editor.waitFor("reload ok"), "") << editor.log();
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();

    writeAndRename(march, plab::test::endlessMarch(marchText));
    std::string timedOut;  // the first "trial ..." line after "trial started"
    timedOut = editor.waitFor("trial timed out");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(timedOut, m, std::regex(R"(trial timed out pid=(\d+))"))) << editor.log();
    const pid_t child = std::stoi(m[1]);
    ASSERT_NE(editor.waitFor("reload failed"), "") << editor.log();
    const std::string error = editor.waitFor("reload error");
    EXPECT_NE(error.find("techniques/march.glsl: the new program did not finish a "), std::string::npos) << error;
    EXPECT_NE(error.find(" frame within 2 s; last good program kept"), std::string::npos) << error;
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();
    EXPECT_TRUE(::kill(child, 0) == -1 && errno == ESRCH) << "the trial's child " << child << " is still there";

    writeAndRename(march, marchText);  // fixed, and a new colour: both drawn
    writeAndRename(frag, solid(original, 0.0f, 1.0f, 1.0f));
    bool cyan = false;
    while (!cyan && editor.waitFor("reload ok") != "") cyan = near(centreColour(shot, editor.log()), 0.0f, 1.0f, 1.0f);
    EXPECT_TRUE(cyan) << editor.log();
    EXPECT_EQ(editor.close(), 0) << editor.log();
}

TEST(Editor, AShaderThatNeverFinishesAFrameIsRefusedAndTheLastGoodProgramDraws) { refusesAShaderThatNeverFinishes("warm"); }
// The same with a `plab render` process per save (--trial spawn, kept to compare with).
TEST(Editor, TheSpawnTrialRefusesItToo) { refusesAShaderThatNeverFinishes("spawn"); }

// The warm trial (the default): one child for the session tries the frame the editor draws next,
// then the full one. A save whose loop never ends only in the right part of the viewport finishes
// the reduced frame (the editor may draw it there) and not the full one: it is refused at its file
// with the full frame's size, the last good program (magenta) draws the settled frame, and the
// child is the same one that tried the good save before (spawns=1). The fix is answered by a new
// child (spawns=2) and drawn.
TEST(Editor, ALoopInPartOfTheViewportIsRefusedByTheFullFrameOfTheWarmTrial) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("partial");
    const fs::path shaders = plab::test::copyShaders(dir / "shaders"), shot = dir / "shot.png";
    const fs::path frag = shaders / "parallax.frag", march = shaders / "techniques" / "march.glsl";
    const std::string original = readText(frag), marchText = readText(march);

    LiveEditor editor(shaders, shot, "--frame-limit 2");
    ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();
    writeAndRename(frag, solid(original, 1.0f, 0.0f, 1.0f));
    ASSERT_NE(editor.waitFor("reload ok"), "") << editor.log();  // its screenshot line came before it
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();
    const auto vp = viewportOf(editor.log());
    ASSERT_TRUE(vp) << editor.log();

    writeAndRename(march, plab::test::endlessMarchRightOf(marchText, vp->w * 3 / 5));
    const std::string timedOut = editor.waitFor("trial timed out");
    EXPECT_NE(timedOut.find("spawns=1"), std::string::npos) << editor.log();
    const std::string error = editor.waitFor("reload error");
    EXPECT_NE(error.find("techniques/march.glsl: the new program did not finish a " + std::to_string(vp->w) + "x" +
                         std::to_string(vp->h) + " frame within 2 s; last good program kept"),
              std::string::npos)
        << error << editor.log();
    EXPECT_TRUE(near(centreColour(shot, editor.log()), 1.0f, 0.0f, 1.0f)) << editor.log();

    writeAndRename(march, marchText);  // fixed, and a new colour: both drawn by a new child
    writeAndRename(frag, solid(original, 0.0f, 1.0f, 1.0f));
    bool cyan = false;
    while (!cyan && editor.waitFor("reload ok") != "") cyan = near(centreColour(shot, editor.log()), 0.0f, 1.0f, 1.0f);
    EXPECT_TRUE(cyan) << editor.log();
    EXPECT_NE(editor.waitFor("spawns=2"), "") << editor.log();
    EXPECT_EQ(editor.close(), 0) << editor.log();
}

// The in-app shader editor: a line appended and saved through the panel is the file's new text
// and hot-reloads; a clean buffer then follows a change on disk; a broken line is reported at
// its file:line and marked on that line in the panel (a red marker in the screenshot).
int linesBefore(const std::string& text) { return int(std::count(text.begin(), text.end(), '\n')); }

std::optional<Rect> markerOf(const std::string& log, const std::string& fileLine) {
    const std::regex re("shader editor: marker " + fileLine + R"( at (\d+),(\d+) (\d+)x(\d+))");
    std::smatch m;
    if (!std::regex_search(log, m, re)) return std::nullopt;
    return Rect{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
}

double redFraction(const plab::Image& im, Rect r) {
    int red = 0, all = 0;
    for (int y = r.y; y < r.y + r.h; ++y)
        for (int x = r.x; x < r.x + r.w; ++x, ++all)
            if (im.at(x, y, 0) > 0.75f && im.at(x, y, 1) < 0.35f && im.at(x, y, 2) < 0.35f) ++red;
    return all ? double(red) / all : 0.0;
}

TEST(ShaderEditorPanel, SavesThroughTheReloadPathFollowsTheDiskAndMarksTheErrorLine) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("shader_editor");
    const fs::path shaders = dir / "shaders", shot = dir / "shot.png";
    fs::copy(fs::path(PLAB_SOURCE_DIR) / "shaders", shaders, fs::copy_options::recursive);
    const fs::path frag = shaders / "parallax.frag";
    const std::string original = readText(frag);
    ASSERT_FALSE(original.empty());
    ASSERT_EQ(original.back(), '\n') << "the expected text below assumes a final newline";

    {  // A good edit, saved: the file holds it, the reload succeeds; then the disk changes.
        LiveEditor editor(shaders, shot, "--edit-shader parallax.frag --append-shader-line '// edited in plab' --save-shader");
        ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();
        ASSERT_NE(editor.waitFor("shader editor: saved parallax.frag"), "") << editor.log();
        EXPECT_EQ(readText(frag), original + "// edited in plab\n");
        const std::string reload = editor.waitFor("reload ");
        EXPECT_NE(reload.find("reload ok"), std::string::npos) << editor.log();
        EXPECT_FALSE(markerOf(editor.log(), R"(parallax\.frag:\d+)").has_value()) << editor.log();

        const std::string theirs = original + "// changed elsewhere\n// twice\n";
        writeAndRename(frag, theirs);
        const std::string seen = editor.waitFor("shader editor: parallax.frag changed on disk");
        EXPECT_NE(seen.find("buffer follows the disk (" + std::to_string(linesBefore(theirs) + 1) + " lines)"),
                  std::string::npos) << editor.log();
        EXPECT_NE(editor.waitFor("reload ok"), "") << editor.log();
        EXPECT_EQ(editor.close(), 0) << editor.log();
        writeText(frag, original);
    }
    {  // A broken edit, saved: the error names its line and the panel marks that line.
        const int line = linesBefore(original) + 1;
        LiveEditor editor(shaders, shot, "--edit-shader parallax.frag --append-shader-line 'this is not glsl;' --save-shader");
        ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();
        ASSERT_NE(editor.waitFor("reload failed"), "") << editor.log();
        const std::string error = editor.waitFor("reload error");
        EXPECT_NE(error.find("parallax.frag:" + std::to_string(line) + ": error"), std::string::npos)
            << error << editor.log();
        // The marker line is logged in the frame the screenshot was taken of (before "reload failed").
        const auto marker = markerOf(editor.log(), "parallax\\.frag:" + std::to_string(line));
        ASSERT_TRUE(marker) << editor.log();
        ASSERT_GT(marker->w, 4);
        ASSERT_GT(marker->h, 4);
        const plab::Image im = plab::readImage(shot.string());
        ASSERT_LE(marker->x + marker->w, im.width);
        ASSERT_LE(marker->y + marker->h, im.height);
        EXPECT_GT(redFraction(im, *marker), 0.8) << editor.log();
        // One line up there is no marker: the red belongs to the named line only.
        const Rect above{marker->x, marker->y - marker->h - 2, marker->w, marker->h};
        if (above.y >= 0) {
            EXPECT_LT(redFraction(im, above), 0.1);
        }
        EXPECT_EQ(editor.close(), 0) << editor.log();
    }
}

TEST(ShaderEditorPanel, AChangeOnDiskNeverReplacesUnsavedEdits) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("shader_editor_dirty");
    const fs::path shaders = dir / "shaders", shot = dir / "shot.png";
    fs::copy(fs::path(PLAB_SOURCE_DIR) / "shaders", shaders, fs::copy_options::recursive);
    const fs::path frag = shaders / "parallax.frag";
    const std::string original = readText(frag);

    LiveEditor editor(shaders, shot, "--edit-shader parallax.frag --append-shader-line '// my unsaved edit'");
    ASSERT_NE(editor.waitFor("editor ready"), "") << editor.log();
    const std::string appended = editor.waitFor("shader editor: appended line");
    ASSERT_NE(appended.find("unsaved"), std::string::npos) << editor.log();
    EXPECT_EQ(readText(frag), original);  // appending alone writes nothing

    const std::string theirs = original + "// theirs\n";
    writeAndRename(frag, theirs);
    const std::string seen = editor.waitFor("shader editor: parallax.frag changed on disk");
    EXPECT_NE(seen.find("unsaved edits: buffer kept (" + std::to_string(linesBefore(original) + 2) + " lines)"),
              std::string::npos) << editor.log();
    EXPECT_NE(editor.waitFor("reload ok"), "") << editor.log();  // the program follows the disk
    EXPECT_EQ(readText(frag), theirs);  // and the editor wrote nothing over it
    EXPECT_EQ(editor.close(), 0) << editor.log();
}


// The Variants panel's toggles (scripted through the same functions as its checkboxes) switch
// the variant live: the editor's logged key and kept/dropped lists are `plab variants`' for the
// saved preset, and the viewport is what `plab render` draws for it.
std::string lastMatch(const std::string& text, const std::regex& re, int group) {
    std::string out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
        out = (*it)[group];
    return out;
}

TEST(VariantsPanel, TogglingEffectsSwitchesTheVariantLiveAsPlabVariantsSaysForTheSavedPreset) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("variants");
    const std::string shot = (dir / "editor.png").string(), saved = (dir / "saved.json").string();
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + preset("default.json") +
                                     " --window 900x600 --frames 6 --log-reloads --toggle-effect "
                                     "self_shadow,silhouette_clip --screenshot " + shot + " --save-as " + saved);
    ASSERT_EQ(r.status, 0) << r.out;
    static const std::regex variantRe(R"(variant key=(0x[0-9a-f]+) kept=(\S+) dropped=(.*))");
    std::smatch first;
    ASSERT_TRUE(std::regex_search(r.out, first, variantRe)) << r.out;
    const std::string key = lastMatch(r.out, variantRe, 1), kept = lastMatch(r.out, variantRe, 2),
                      dropped = lastMatch(r.out, variantRe, 3);
    EXPECT_EQ(std::string(first[2]), "lighting") << r.out;  // as opened
    EXPECT_NE(std::string(first[1]), key) << r.out;          // switched
    EXPECT_EQ(kept, "lighting,self_shadow") << r.out;
    // silhouette_clip was asked for but cannot show under `repeat`: dropped with the filter's reason.
    EXPECT_NE(dropped.find("silhouette_clip("), std::string::npos) << r.out;

    const CommandResult v = runShell(std::string(PLAB_EXE) + " variants " + saved);
    ASSERT_EQ(v.status, 0) << v.out;
    EXPECT_NE(v.out.find("key: " + key + "\n"), std::string::npos) << v.out << r.out;
    EXPECT_NE(v.out.find("kept: lighting, self_shadow\n"), std::string::npos) << v.out;
    static const std::regex reasonRe(R"(dropped: silhouette_clip: (.*)\n)");
    std::smatch reason;
    ASSERT_TRUE(std::regex_search(v.out, reason, reasonRe)) << v.out;
    EXPECT_NE(dropped.find("silhouette_clip(" + std::string(reason[1]) + ")"), std::string::npos) << r.out << v.out;

    const auto vp = viewportOf(r.out);
    ASSERT_TRUE(vp) << r.out;
    const std::string ref = (dir / "render.png").string();
    ASSERT_EQ(runShell(std::string(PLAB_EXE) + " render " + saved + " -o " + ref + " --size " + std::to_string(vp->w) +
                       "x" + std::to_string(vp->h)).status, 0);
    const plab::ImageComparison cmp = plab::compareImages(crop(plab::readImage(shot), *vp), plab::readImage(ref), 0.02);
    EXPECT_FALSE(cmp.sizeMismatch);
    EXPECT_LE(cmp.failFraction, 0.001) << "mean " << cmp.meanError;
}

// Opening a scene whose cone map takes a while to build (fBm noise at 768x768): the worker builds it
// while the window keeps drawing frames (the log counts them; no time is asserted), and the last
// frame shows the cone technique itself, as plab render draws it.
TEST(Editor, AStructureBuildsOffTheUiThreadWhileFramesAreDrawn) {
    ASSERT_TRUE(haveXvfb()) << "xvfb-run is missing: run scripts/deps.sh";
    const fs::path dir = scratch("structure");
    const std::string scene = (dir / "cone_noise.json").string(), shot = (dir / "editor.png").string();
    {
        std::ofstream out(scene);
        out << R"({"plab_preset": 1, "technique": {"name": "cone", "height_scale": 0.08},
                  "height_map": {"generator": "noise", "size": [768, 768]}, "effects": []})";
    }
    const CommandResult r = runShell(std::string(plab::test::kXvfbRun) + PLAB_EXE + " edit " + scene +
                                     " --window 700x500 --frames 2 --log-reloads --screenshot " + shot);
    ASSERT_EQ(r.status, 0) << r.out;
    static const std::regex ready(R"(structure ready: (\d+) frames drawn meanwhile)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, ready)) << r.out;
    EXPECT_GE(std::stoi(m[1]), 2) << r.out;
    EXPECT_NE(r.out.find("structure building: cone map for cone; drawing pom meanwhile"), std::string::npos) << r.out;
    const auto vp = viewportOf(r.out);
    ASSERT_TRUE(vp) << r.out;
    const std::string ref = (dir / "render.png").string();
    ASSERT_EQ(runShell(std::string(PLAB_EXE) + " render " + scene + " -o " + ref + " --size " + std::to_string(vp->w) +
                       "x" + std::to_string(vp->h))
                  .status,
              0);
    const plab::ImageComparison cmp = plab::compareImages(crop(plab::readImage(shot), *vp), plab::readImage(ref), 0.02);
    EXPECT_FALSE(cmp.sizeMismatch);
    EXPECT_LE(cmp.failFraction, 0.001) << "mean " << cmp.meanError;
}

}  // namespace
