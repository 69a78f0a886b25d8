// `plab export PRESET -o FILE [--format glsl|glsl-es|spirv|hlsl|msl] [--function]`: the preset's
// shader variant as one self-contained fragment shader in that format (translate/export_formats.h),
// written atomically, and for the SPIR-V formats the interface's JSON side file FILE.json; with
// --function, the technique alone as the function plabShiftedUv (no side file); with --data DIR,
// the textures it reads and a manifest (io/export_data.h). Refuses to write
// over the preset itself. Loads the preset's maps (the baked constants hold the map's size and
// structures' parameters); needs no GL context.
#include <filesystem>

#include <fmt/format.h>

#include "cli/common.h"
#include "gl/shader_export.h"
#include "gl/shader_source.h"
#include "io/atomic_file.h"
#include "io/export_data.h"
#include "translate/export_formats.h"

namespace plab::cli {

namespace {
namespace fs = std::filesystem;

struct ExportOptions {
    std::string preset;
    std::string output;
    std::string format = "glsl";
    bool function = false;
    std::string data;  // --data DIR
};

int runExport(const ExportOptions& o, const GlobalOptions& global) {
    const ExportFormatInfo* format = findExportFormat(o.format);
    if (!format) throw UsageError(fmt::format("--format {}: unknown format (known: {})", o.format, exportFormatNames()));
    const std::string sideFile = o.output + ".json";
    auto isPreset = [&](const std::string& path) {
        std::error_code ec;
        return fs::equivalent(o.preset, path, ec) ||
               fs::absolute(o.preset).lexically_normal() == fs::absolute(path).lexically_normal();
    };
    if (isPreset(o.output))
        throw UsageError(fmt::format("-o {}: is the preset itself; export writes a shader, never over its preset", o.output));
    if (format->format != ExportFormat::Glsl && !o.function && isPreset(sideFile))
        throw UsageError(fmt::format("-o {}: its side file {} is the preset itself; export never writes over its preset",
                                     o.output, sideFile));
    const std::string shaderDir = findShaderDir(global.shaders);
    const LoadedScene scene = loadScene(o.preset);
    const ExportInput input = exportInputFor(scene.preset, scene.heightMap, o.preset);
    const FormatOutput out = o.function ? exportFunctionInFormat(shaderDir, input, *format)
                                        : exportInFormat(shaderDir, input, *format);
    // Everything is made (and the data folder checked) before anything is written: a refused
    // variant or folder leaves no file.
    if (!o.data.empty()) checkExportDataDir(o.data, o.preset);
    size_t dataFiles = 0;
    if (!o.data.empty())
        dataFiles = writeExportData(scene, {o.preset, format->name, format->structures2D, o.function}, o.data)["textures"].size();
    writeFileAtomically(o.output, out.bytes);
    if (out.layout) writeFileAtomically(sideFile, *out.layout);
    fmt::print("wrote {} ({}, {}{}){}{}\n", o.output, techniqueName(scene.preset.technique.kind),
               o.function ? "the function plabShiftedUv, " : "", format->description,
               out.layout ? " and " + sideFile : std::string(),
               o.data.empty() ? std::string()
                              : fmt::format("; its data in {} ({} textures{}, manifest.json)", o.data, dataFiles,
                                            o.function ? "" : ", mesh, camera"));
    return kExitOk;
}
}  // namespace

void registerExport(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<ExportOptions>();
    CLI::App* sub = app.add_subcommand("export", "Write the preset's shader as one self-contained fragment shader (GLSL, GLSL ES, SPIR-V, HLSL, MSL)");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    sub->add_option("-o,--output", opts->output, "Shader file to write (never the preset)")->required();
    sub->add_option("--format", opts->format,
                    "Output format: glsl (4.50, default), glsl-es (3.00), spirv (Vulkan; with FILE.json), hlsl (SM 5.0), "
                    "msl (2.1); all but glsl come from the SPIR-V through SPIRV-Cross, with FILE.json");
    sub->add_flag("--function", opts->function,
                  "Write the technique as one function, plabShiftedUv(its textures, To, E, footprint), for an engine's own material "
                  "(glsl, glsl-es, hlsl, msl; no side file)");
    sub->add_option("--data", opts->data,
                    "Also write the textures the variant reads (EXR; raw float32 for the pyramid buffer and the distance "
                    "volume), the mesh and camera, and DIR/manifest.json (a new, empty or earlier --data folder)");
    sub->callback([opts, &global, &exitCode] { exitCode = runExport(*opts, global); });
}

}  // namespace plab::cli
