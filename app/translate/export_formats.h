// `plab export --format`: one table of the formats and the one function that makes each from a
// preset's export input. glsl is gl/shader_export.h's text as it is; spirv compiles the Vulkan
// flavour of the same export with glslang; hlsl, msl and glsl-es are SPIRV-Cross's translations of
// that SPIR-V (glsl-es from the PLAB_STRUCTURES_2D variant: no buffer texture, no textureGather).
// The SPIR-V formats come with a JSON side file of the interface, by SPIRV-Cross reflection.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "gl/shader_export.h"
#include "translate/shader_translate.h"

namespace plab {

enum class ExportFormat { Glsl, GlslEs, Spirv, Hlsl, Msl };

struct ExportFormatInfo {
    ExportFormat format;
    const char* name;         // --format's value
    const char* description;  // what is written, for --help and the success line
    bool binary;
    std::optional<CrossTarget> cross;  // SPIRV-Cross's target; none: glsl or spirv itself
    bool structures2D;                 // the variant without buffer textures and gathers
};

inline constexpr ExportFormatInfo kExportFormats[] = {
    {ExportFormat::Glsl, "glsl", "GLSL 4.50 core fragment shader", false, std::nullopt, false},
    {ExportFormat::GlslEs, "glsl-es", "GLSL ES 3.00 (WebGL2) fragment shader", false, CrossTarget::GlslEs300, true},
    {ExportFormat::Spirv, "spirv", "SPIR-V 1.0 binary for Vulkan 1.0, fragment stage", true, std::nullopt, false},
    {ExportFormat::Hlsl, "hlsl", "HLSL Shader Model 5.0 pixel shader", false, CrossTarget::Hlsl50, false},
    {ExportFormat::Msl, "msl", "Metal Shading Language 2.1 fragment function", false, CrossTarget::Msl21, false},
};

const ExportFormatInfo* findExportFormat(std::string_view name);
std::string exportFormatNames();  // "glsl, glsl-es, spirv, hlsl, msl"

struct FormatOutput {
    std::string bytes;                  // the file (SPIR-V: its little-endian words)
    std::optional<std::string> layout;  // the side file (FILE.json), for the SPIR-V formats
};

// The preset's variant in `format`. `input.target` and `input.structures2D` are set from the
// format. Throws ShaderSourceError (the sources), TranslateError (a compiler, or a feature the
// format cannot express: one line naming it).
FormatOutput exportInFormat(const std::string& shaderDir, ExportInput input, const ExportFormatInfo& format);

// `plab export --function`: the preset's technique as the function plabShiftedUv
// (shaders/export_function.frag) in `format`, with its header. glsl is the expanded source; glsl-es,
// hlsl and msl are SPIRV-Cross's translation of the function compiled in a host shader, with the
// host's entry point and stage variables removed (removeHostEntryPoint). Refuses spirv (SPIR-V has
// no free function) with a TranslateError.
FormatOutput exportFunctionInFormat(const std::string& shaderDir, ExportInput input, const ExportFormatInfo& format);

// SPIRV-Cross's translation of a host shader, less its entry point: every top-level declaration
// (a preprocessor line, a statement, a struct or function with its braces) that names the host's
// stage variables and textures (plabHost*, also inside SPIRV-Cross's sampler names), SPIRV-Cross's entry-point structs and wrappers (SPIRV_Cross_Input,
// SPIRV_Cross_Output, frag_main, main0, main0_in, main0_out) or defines main, and the #version line.
// Declarations are dropped whole; no other text changes.
std::string removeHostEntryPoint(const std::string& text);

// The side file's JSON (docs/design.md "Export formats"): reflectInterface(spirv) with the
// preset's value beside each uniform-block member ("default").
nlohmann::ordered_json layoutJson(const std::vector<uint32_t>& spirv, const ExportedShader& shader, const ExportInput& input,
                          const ExportFormatInfo& format);

}  // namespace plab
