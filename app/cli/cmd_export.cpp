// `plab export PRESET -o FILE [--format glsl]`: the preset's shader variant as one self-contained
// GLSL 4.50 fragment shader (gl/shader_export.h), written atomically. Refuses to write over the
// preset itself. Loads the preset's maps (the baked constants hold the map's size and structures'
// parameters); needs no GL context.
#include <filesystem>

#include <fmt/format.h>

#include "cli/common.h"
#include "gl/shader_export.h"
#include "gl/shader_source.h"
#include "io/atomic_file.h"

namespace plab::cli {

namespace {
namespace fs = std::filesystem;

struct ExportOptions {
    std::string preset;
    std::string output;
    std::string format = "glsl";
};

int runExport(const ExportOptions& o, const GlobalOptions& global) {
    if (o.format != "glsl") throw UsageError(fmt::format("--format {}: unknown format (known: glsl)", o.format));
    std::error_code ec;
    if (fs::equivalent(o.preset, o.output, ec) ||
        fs::absolute(o.preset).lexically_normal() == fs::absolute(o.output).lexically_normal())
        throw UsageError(fmt::format("-o {}: is the preset itself; export writes a shader, never over its preset", o.output));
    const std::string shaderDir = findShaderDir(global.shaders);
    const LoadedScene scene = loadScene(o.preset);
    const ExportInput in = exportInputFor(scene.preset, scene.heightMap, o.preset);
    writeFileAtomically(o.output, exportFragmentShader(shaderDir, in));
    fmt::print("wrote {} ({}, GLSL 4.50 fragment shader)\n", o.output, techniqueName(scene.preset.technique.kind));
    return kExitOk;
}
}  // namespace

void registerExport(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<ExportOptions>();
    CLI::App* sub = app.add_subcommand("export", "Write the preset's shader as one self-contained GLSL 4.50 fragment shader");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    sub->add_option("-o,--output", opts->output, "Shader file to write (never the preset)")->required();
    sub->add_option("--format", opts->format, "Output format: glsl (the only one)");
    sub->callback([opts, &global, &exitCode] { exitCode = runExport(*opts, global); });
}

}  // namespace plab::cli
