// The shader compilers plab export uses, as libraries (no GL, no files): glslang compiles the
// Vulkan-flavoured GLSL 4.50 fragment shader (gl/shader_export.h ExportTarget::Vulkan) to SPIR-V;
// SPIRV-Cross turns that SPIR-V into GLSL ES 3.00, HLSL Shader Model 5.0 or MSL 2.1 and reflects
// its bindings and uniform-block layout. glslang's own front ends check GLSL ES and HLSL text
// (the export tests). Nothing here edits shader text: every output is a compiler's.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace plab {

// A shader the compilers refuse, or a feature a target cannot express: bad input (exit 2), one
// line ("FORMAT: WHAT").
struct TranslateError : ErrorOf<ErrorKind::BadInput, false> {
    using ErrorOf::ErrorOf;
};

enum class CrossTarget { GlslEs300, Hlsl50, Msl21 };

// GLSL 4.50 for Vulkan 1.0 (SPIR-V 1.0), fragment stage, entry point main; OpName kept for every
// variable and block member (no optimisation, no stripping). Throws TranslateError with glslang's
// first error line.
std::vector<uint32_t> compileVulkanFragment(const std::string& glsl);

// SPIR-V to the target's text (GLSL ES: the uniform block as one struct uniform, `uniform
// PlabUniforms plab;`, which WebGL2 clients set member by member, "plab.uEyePosition"). The names of the SPIR-V (plab's uniforms, samplers, varyings,
// outputs) are kept; the uniform block's instance, unnamed in the source, is named `plab`, and a
// constant of a struct type named in `constantNames` (type name -> constant name: SPIR-V constants
// carry no name) is given that name instead of an `_ID`. Only the resources and stage variables
// the entry point reaches are declared (SPIRV-Cross's active interface: a variant's technique
// reads its own textures alone, shaders/techniques/dispatch.glsl), as reflectInterface lists them.
// Throws TranslateError naming the target and SPIRV-Cross's reason.
std::string crossCompile(const std::vector<uint32_t>& spirv, CrossTarget target,
                         const std::map<std::string, std::string>& constantNames = {});

// The fragment shader's interface as SPIRV-Cross reflects it, the resources and stage variables
// the entry point reaches (what a host must bind or feed):
//   {"descriptor_bindings": [{"name", "set", "binding", "type", "descriptor_type"}...],
//    "uniform_blocks": [{"name", "set", "binding", "size", "members": [{"name", "offset", "type",
//                        "size"}...]}...],
//    "push_constants": [...the same, without set and binding...],
//    "inputs": [{"name", "location", "type"}...], "outputs": [...]}
// Types are GLSL's names (vec3, mat4, uint, sampler2D, samplerBuffer, sampler3D).
nlohmann::ordered_json reflectInterface(const std::vector<uint32_t>& spirv);

// glslang's front end over `text` (one fragment shader): nullopt when it compiles, else the log.
// GLSL ES reads the text's own #version (300 es); HLSL is Shader Model 5.0 with entry `main`.
enum class FrontEnd { GlslEs, Hlsl };
std::optional<std::string> frontEndErrors(const std::string& text, FrontEnd language);

}  // namespace plab
