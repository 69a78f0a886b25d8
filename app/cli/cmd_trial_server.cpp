// `plab trial-server PRESET DIR` (not in --help; the editor starts it, platform/warm_trial.h): the
// warm frame trial. One process keeps its OSMesa context, the scene's maps and structures, and
// tries each rebuilt program on the frames the editor is about to draw, so a save costs a compile
// and those frames, not a process start, a scene load and llvmpipe's start-up.
//
// Protocol, one line each way (numbers only; the preset is always the file PRESET, rewritten by
// the editor before each request; messages go to files in DIR):
//   in:  "try ID SCENE LIMIT_S W1 H1 [W2 H2 ...]"   SCENE: the editor's scene generation (when
//        it differs from the last request's, the maps and structures are loaded again)
//   out: "begin ID"           the request is being worked on
//        "built ID"           scene ready, program rebuilt from disk and its code generated
//        "passed ID I MS"     frame I (0-based, the request's Ith size) finished in MS ms
//        "done ID"            every frame passed
//        "failed ID"          the program (or the scene) did not build: DIR/failed.txt says why
// A frame past LIMIT_S ends the process (FrameDeadline: the marker line naming "trial ID" on
// stderr, exit 3); the editor then respawns it for the next request.
#include <poll.h>
#include <unistd.h>

#include <cerrno>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/common.h"
#include "cli/frame_deadline.h"
#include "core/camera.h"
#include "core/limits.h"
#include "core/mesh.h"
#include "gl/shader_source.h"
#include "io/preset_io.h"

namespace plab::cli {

namespace {
// The empty draws' limit beyond the frame's: code generation (~0.1-0.2 s here) plus margin.
constexpr double kWarmUpAllowanceSeconds = 10.0;

struct TrialServerOptions {
    std::string preset;
    std::string dir;
};

struct TryRequest {
    unsigned long long id = 0, scene = 0;
    double limitSeconds = 0.0;
    std::vector<glm::ivec2> sizes;
};

bool parseRequest(const std::string& line, TryRequest& r) {
    std::istringstream in(line);
    std::string verb;
    if (!(in >> verb >> r.id >> r.scene >> r.limitSeconds) || verb != "try") return false;
    int w = 0, h = 0;
    r.sizes.clear();
    while (in >> w >> h)
        r.sizes.push_back({int(kRenderSizeRange.clamp(w, 1)), int(kRenderSizeRange.clamp(h, 1))});
    return true;
}

// The newest whole request line on stdin, waiting for one; older ones already there are skipped
// (saves that a newer save superseded while the last frame was tried). False at end of input.
bool nextRequest(std::string& pending, std::string& line) {
    char buf[4096];
    for (;;) {
        const size_t last = pending.rfind('\n');
        pollfd p{STDIN_FILENO, POLLIN, 0};
        const bool more = ::poll(&p, 1, 0) > 0;
        if (last != std::string::npos && !more) {
            size_t begin = 0;
            if (last > 0)
                if (const size_t before = pending.rfind('\n', last - 1); before != std::string::npos) begin = before + 1;
            line = pending.substr(begin, last - begin);
            pending.erase(0, last + 1);
            return true;
        }
        const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        pending.append(buf, size_t(n));
    }
}

void reply(const std::string& line) {
    std::fputs((line + "\n").c_str(), stdout);
    std::fflush(stdout);
}

// The failure's text where the editor reads it: written whole, then renamed into place.
void writeFailure(const std::string& dir, const std::string& text) {
    const std::string path = dir + "/failed.txt", tmp = path + ".tmp";
    { std::ofstream(tmp, std::ios::binary) << text; }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
}

int runTrialServer(const TrialServerOptions& o, const GlobalOptions& global) {
    Headless gl(global);
    std::optional<LoadedScene> scene;
    unsigned long long sceneGeneration = 0;
    using Clock = std::chrono::steady_clock;
    std::string pending, line;
    while (nextRequest(pending, line)) {
        TryRequest r;
        if (!parseRequest(line, r)) {
            std::fprintf(stderr, "plab trial-server: not a request: %s\n", line.c_str());
            continue;
        }
        reply(fmt::format("begin {}", r.id));
        try {
            if (!scene || r.scene != sceneGeneration) {  // maps, mesh or structures changed: load them
                scene.reset();
                scene = loadScene(o.preset);
                gl.renderer.setScene(scene->preset, scene->heightMap, scene->albedo, scene->normalMap);
                sceneGeneration = r.scene;
            } else {  // the view only: the maps and any structure stay (Renderer::setView)
                Preset view = loadPreset(o.preset);
                view.mesh.fileMesh = scene->preset.mesh.fileMesh;
                if (view.mesh.fileMesh && view.camera.frameMesh) {
                    const MeshBounds b = meshBounds(*view.mesh.fileMesh);
                    frameBounds(view.camera, b.lo, b.hi);
                }
                gl.renderer.setView(view);
            }
            const Renderer::Reload reload = gl.renderer.rebuildProgram();
            if (!reload.ok) {
                writeFailure(o.dir, formatCompileMessages(reload.messages));
                reply(fmt::format("failed {}", r.id));
                continue;
            }
            {  // code generation; the vertex stage runs here (a zero scissor stops only fragments)
                const FrameDeadline deadline(r.limitSeconds + kWarmUpAllowanceSeconds, fmt::format("trial {}", r.id));
                gl.renderer.warmUp();
            }
            reply(fmt::format("built {}", r.id));
            for (size_t i = 0; i < r.sizes.size(); ++i) {
                gl.renderer.setRenderSize(r.sizes[i]);
                {  // a new size may need new targets: allocated outside the frame's limit
                    const FrameDeadline deadline(r.limitSeconds + kWarmUpAllowanceSeconds, fmt::format("trial {}", r.id));
                    gl.renderer.warmUp();
                }
                const Clock::time_point start = Clock::now();
                {
                    const FrameDeadline deadline(r.limitSeconds, fmt::format("trial {}", r.id));
                    gl.renderer.render(true);
                }
                reply(fmt::format("passed {} {} {:.1f}", r.id, i,
                                  std::chrono::duration<double, std::milli>(Clock::now() - start).count()));
            }
            reply(fmt::format("done {}", r.id));
        } catch (const std::exception& e) {
            scene.reset();  // a failed load leaves no scene to reuse
            writeFailure(o.dir, e.what());
            reply(fmt::format("failed {}", r.id));
        }
    }
    return kExitOk;
}
}  // namespace

void registerTrialServer(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<TrialServerOptions>();
    CLI::App* sub = app.add_subcommand("trial-server", "The editor's warm frame trial (started by the editor)");
    sub->group("");  // not listed in --help: a protocol, not a command for people
    sub->add_option("preset", opts->preset, "The preset file the editor rewrites before each request")->required();
    sub->add_option("dir", opts->dir, "Where failure messages are written")->required();
    sub->callback([opts, &global, &exitCode] { exitCode = runTrialServer(*opts, global); });
}

}  // namespace plab::cli
