// `plab render PRESET -o OUT.png [--size WxH]`: one frame through OSMesa, 8-bit sRGB PNG.
#include <fmt/format.h>

#include "cli/common.h"
#include "io/image_io.h"

namespace plab::cli {

namespace {
struct RenderOptions {
    std::string preset;
    std::string output;
    std::string size;
};

int runRender(const RenderOptions& o, const GlobalOptions& global) {
    LoadedScene scene = loadScene(o.preset);
    if (!o.size.empty()) scene.preset.renderSize = parseSize(o.size, "--size");
    Headless gl(global);
    gl.renderer.setScene(scene.preset, scene.heightMap, scene.albedo);
    gl.renderer.render();
    writePng8(rgbOf(gl.renderer.readback(false).color), o.output);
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
    sub->add_option("--size", opts->size, "Render size WIDTHxHEIGHT (default: the preset's)");
    sub->callback([opts, &global, &exitCode] { exitCode = runRender(*opts, global); });
}

}  // namespace plab::cli
