// `plab render PRESET -o OUT.png [--size WxH] [--time-limit S]`: one frame through OSMesa, 8-bit
// sRGB PNG. A frame that does not finish within the limit stops the command (exit 3, one line).
#include <fmt/format.h>

#include "cli/common.h"
#include "cli/frame_deadline.h"
#include "io/image_io.h"

namespace plab::cli {

namespace {
struct RenderOptions {
    std::string preset;
    std::string output;
    SizeOption size;
    double timeLimit = kDefaultFrameTimeLimitSeconds;
};

int runRender(const RenderOptions& o, const GlobalOptions& global) {
    LoadedScene scene = loadScene(o.preset);
    if (given(o.size)) scene.preset.renderSize = sizeOf(o.size);
    Headless gl(global);
    gl.renderer.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
    Image color;
    gl.renderer.warmUp();  // the compile is not the frame's: the limit starts after it
    {
        const FrameDeadline deadline(o.timeLimit, o.preset);
        gl.renderer.render();
        color = gl.renderer.readback(false).color;
    }
    writePng8(rgbOf(color), o.output);
    fmt::print("wrote {} ({}x{}, {}, {})\n", o.output, scene.preset.renderSize.x, scene.preset.renderSize.y,
               techniqueName(scene.preset.technique.kind), gl.renderer.rendererName());
    return kExitOk;
}
}  // namespace

void registerRender(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand("render", "Render a preset headlessly (OSMesa) to an 8-bit sRGB PNG");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    sub->add_option("-o,--output", opts->output, "PNG file to write")->required();
    addSizeOption(sub, "--size", opts->size, "Render size (default: the preset's)");
    addTimeLimitOption(sub, opts->timeLimit, kDefaultFrameTimeLimitSeconds);
    sub->callback([opts, &global, &exitCode] { exitCode = runRender(*opts, global); });
}

}  // namespace plab::cli
