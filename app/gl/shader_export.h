// `plab export`: one self-contained GLSL 4.50 fragment shader for a preset's variant (technique and
// kept effects, core/variant.h), from the same sources the renderer builds: every #include
// resolved, the variant's #if blocks resolved and the other branches dropped, plab's
// `#line N SOURCE_INDEX` markers removed (file boundaries become comments), the technique
// parameters baked in as a constant and every other uniform given the preset's value as its
// default. A header comment says what the shader expects. File access only; no GL calls.
#pragma once

#include <string>
#include <vector>

#include "core/heightmap.h"
#include "core/preset.h"
#include "core/technique_params.h"

namespace plab {

// Which GLSL the exporter writes. OpenGl: `--format glsl`, loose uniforms with defaults. Vulkan:
// the source of the SPIR-V formats (translate/shader_translate.h compiles it with glslang): every sampler
// at `set = 0`, the plain uniforms gathered in one std140 block PlabUniforms at set 0, binding
// kUniformBlockBinding (their defaults listed, since a block has no initialisers), the varyings
// at explicit locations 0-4 in declaration order.
enum class ExportTarget { OpenGl, Vulkan };
inline constexpr int kUniformBlockBinding = 7;  // after the texture bindings 0-6

struct ExportInput {
    Preset preset;           // technique, effects, light, camera, render size
    TechniqueParams params;  // techniqueParams(...) for the preset's map, wrap and structures
    int mapWidth = 0;        // the height map's size (the structures are the map's)
    int mapHeight = 0;
    std::string source;      // what the header names as the origin (the preset's path)
    ExportTarget target = ExportTarget::OpenGl;
    // The PLAB_STRUCTURES_2D variant (core/variant.h): no buffer texture, no textureGather; what
    // GLSL ES 3.00 needs for maxmip and distance.
    bool structures2D = false;
    // `plab export --function`: the technique as one function (shaders/export_function.frag
    // plabShiftedUv) instead of a whole shader. The Vulkan target keeps the file's host entry point
    // (PLAB_EXPORT_HOST), which translate/export_formats.h removes again from SPIRV-Cross's output.
    bool function = false;
};

// One plain uniform of the exported variant: GLSL type, name, and the preset's value as a GLSL
// literal ("vec3(0.0f, 1.0f, 2.0f)", "true", "16").
struct ExportedUniform {
    std::string type;
    std::string name;
    std::string value;
};
struct ExportedShader {
    std::string text;
    std::vector<ExportedUniform> uniforms;  // in declaration order (the block's member order, Vulkan)
};

// The input for `preset` over its loaded height map: the parameter block as the renderer fills it
// (core techniqueParams, with the structures the technique reads built from the in-memory caches).
ExportInput exportInputFor(const Preset& preset, const HeightMap& heightMap, std::string source);

// The exported shader's text. Throws ShaderSourceError (gl/shader_source.h) when the sources cannot
// be expanded, or when they hold something the exporter cannot bake (a uniform without a known
// default, a parameter member without a value): exporting never leaves a uniform silently unset.
std::string exportFragmentShader(const std::string& shaderDir, const ExportInput& input);
ExportedShader exportShader(const std::string& shaderDir, const ExportInput& input);

// The header comment of a function export (`input.function`) for `code`, the function's file in
// `language` (e.g. "HLSL Shader Model 5.0"): the signature as `code` declares it (the definition's
// line), what the caller passes and in which space, the textures it reads. Throws
// ShaderSourceError when `code` defines no plabShiftedUv.
std::string functionHeader(const ExportInput& input, const std::string& language, const std::string& code);

}  // namespace plab
