// `plab export`'s shader (gl/shader_export.h): the renderer's variant of parallax.frag, expanded with
// the parameter block replaced by a constant, then rewritten line by line into plain GLSL 4.50 (or
// its Vulkan flavour, ExportTarget::Vulkan: set 0 bindings, one uniform block, varying locations).
//
// [SECTION] Literals
// [SECTION] Rewriting: #line markers, the variant's #if blocks, uniform defaults
// [SECTION] Header and assembly
#include "gl/shader_export.h"

#include <charconv>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "core/camera.h"
#include "core/effects.h"
#include "core/limits.h"
#include "core/max_pyramid.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "core/variant.h"
#include "gl/shader_source.h"

namespace plab {
namespace {

// ----------------------------------------------------------------------------------------------
// [SECTION] Literals
// ----------------------------------------------------------------------------------------------

// The shortest decimal that reads back as the same float, as a GLSL float literal ("0.08f", "1.0f",
// "1e-05f"): the exported constants are the renderer's values bit for bit.
std::string floatLiteral(float f) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s + "f";
}
std::string vecLiteral(const glm::vec3& v) {
    return fmt::format("vec3({}, {}, {})", floatLiteral(v.x), floatLiteral(v.y), floatLiteral(v.z));
}
std::string matLiteral(const glm::mat4& m) {
    std::string s = "mat4(";
    const float* p = glm::value_ptr(m);  // column-major, as GLSL's constructor takes them
    for (int i = 0; i < 16; ++i) {
        if (i) s += ", ";
        s += floatLiteral(p[i]);
    }
    return s + ")";
}

// TechniqueParams' members by name (shaders/techniques/params.glsl); the constructor's argument
// order is read from the struct's declaration in the source, so a reordered or new member cannot
// be filled silently wrong: one without a value here is an error.
std::map<std::string, std::string> paramValues(const TechniqueParams& p) {
    return {{"heightScale", floatLiteral(p.heightScale)},
            {"referencePlane", floatLiteral(p.referencePlane)},
            {"minSteps", std::to_string(p.minSteps)},
            {"maxSteps", std::to_string(p.maxSteps)},
            {"refineSteps", std::to_string(p.refineSteps)},
            {"coneSteps", std::to_string(p.coneSteps)},
            {"distanceSteps", std::to_string(p.distanceSteps)},
            {"maxmipSteps", std::to_string(p.maxmipSteps)},
            {"mapWidth", std::to_string(p.mapWidth)},
            {"mapHeight", std::to_string(p.mapHeight)},
            {"wrapRepeat", std::to_string(p.wrapRepeat)},
            {"pyramidLevels", std::to_string(p.pyramidLevels)},
            {"distanceVoxel", vecLiteral(p.distanceVoxel)},
            {"distanceScale", floatLiteral(p.distanceScale)},
            {"pyramidMax", floatLiteral(p.pyramidMax)},
            {"stepCap", std::to_string(p.stepCap)},
            {"layersPerPx", std::to_string(p.layersPerPx)},
            {"maxmipLodPx", std::to_string(p.maxmipLodPx)},
            {"filterReads", std::to_string(p.filterReads)},
            {"heightLevels", std::to_string(p.heightLevels)},
            {"reserved1", std::to_string(p.reserved1)},
            {"reserved2", std::to_string(p.reserved2)}};
}

// The default of every plain uniform the fragment sources may declare: what Renderer::render sets
// for this preset (app/gl/renderer.cpp). A uniform not listed here is an export error.
std::map<std::string, std::string> uniformDefaults(const Preset& preset) {
    const glm::ivec2 size = preset.renderSize;
    const CameraFrame cam = cameraFrame(preset.camera, float(size.x) / float(size.y));
    const Light light = preset.light.value_or(Light{});
    const glm::vec3 lightDir =
        glm::length(light.direction) > 0.0f ? glm::normalize(light.direction) : glm::vec3(0.0f, 0.0f, 1.0f);
    return {{"uEyePosition", vecLiteral(cam.eye)},
            {"uViewToEye", vecLiteral(-cam.forward)},
            {"uOrthographic", preset.camera.projection == Projection::Orthographic ? "true" : "false"},
            {"uViewProjection", matLiteral(cam.viewProjection)},
            {"uLightDirection", vecLiteral(lightDir)},
            {"uLightColor", vecLiteral(light.color * light.intensity)},
            {"uAmbient", floatLiteral(light.ambient)},
            {"uShadowSteps", std::to_string(kShadowSteps)},
            {"uShadowSoftening", floatLiteral(kShadowSoftening)},
            {"uLodFadeStart", floatLiteral(kLodFadeStartMip)}};
}

// common/params_block.glsl's stand-in: the struct, then one constant of it.
constexpr std::string_view kParamsFile = "common/params_block.glsl";
constexpr std::string_view kParamsStructFile = "techniques/params.glsl";

// ----------------------------------------------------------------------------------------------
// [SECTION] Rewriting: #line markers, the variant's #if blocks, uniform defaults
// ----------------------------------------------------------------------------------------------

// Evaluates `#if NAME`, `#if NAME != N` and `#if NAME == N` over the variant's integer defines, so
// the exported text holds only the variant's branches (the renderer's compiler drops the same ones).
// A condition of any other form, or on another name, is kept as written with its whole block.
struct ConditionalResolver {
    std::map<std::string, long> values;
    struct Level {
        bool resolved;  // false: kept verbatim
        bool taken;     // resolved: whether the current branch is live
        bool parentLive;
    };
    std::vector<Level> stack;

    bool live() const { return stack.empty() || (stack.back().parentLive && (!stack.back().resolved || stack.back().taken)); }

    std::optional<bool> evaluate(const std::string& cond) const {
        static const std::regex re(R"(^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:(==|!=)\s*(-?\d+))?\s*(//.*)?$)");
        std::smatch m;
        if (!std::regex_match(cond, m, re)) return std::nullopt;
        const auto it = values.find(m[1].str());
        if (it == values.end()) return std::nullopt;
        if (!m[2].matched) return it->second != 0;
        const long n = std::stol(m[3].str());
        return m[2].str() == "==" ? it->second == n : it->second != n;
    }

    // Whether `line` is a directive this resolver consumed; `emit` is set to whether to keep it.
    bool directive(const std::string& line, bool& emit) {
        static const std::regex ifRe(R"(^\s*#\s*if\s+(.*)$)");
        static const std::regex otherIfRe(R"(^\s*#\s*if(n?def)\b.*$)");
        static const std::regex elseRe(R"(^\s*#\s*else\b.*$)");
        static const std::regex elifRe(R"(^\s*#\s*elif\b.*$)");
        static const std::regex endifRe(R"(^\s*#\s*endif\b.*$)");
        std::smatch m;
        const bool parent = live();
        if (std::regex_match(line, m, ifRe)) {
            const std::optional<bool> v = evaluate(m[1].str());
            stack.push_back({v.has_value(), v.value_or(true), parent});
            emit = parent && !v;
            return true;
        }
        if (std::regex_match(line, otherIfRe)) {
            stack.push_back({false, true, parent});
            emit = parent;
            return true;
        }
        if (stack.empty()) return false;
        Level& top = stack.back();
        if (std::regex_match(line, elseRe)) {
            if (top.resolved) top.taken = !top.taken;
            emit = top.parentLive && !top.resolved;
            return true;
        }
        if (std::regex_match(line, elifRe)) {
            if (top.resolved)
                throw ShaderSourceError("plab export: #elif after a variant condition is not supported: " + line);
            emit = top.parentLive;
            return true;
        }
        if (std::regex_match(line, endifRe)) {
            emit = top.parentLive && !top.resolved;
            stack.pop_back();
            return true;
        }
        return false;
    }
};

struct Rewritten {
    std::string text;
    std::vector<ExportedUniform> uniforms;  // in declaration order, for the header and the block
};

// The Vulkan flavour's one uniform block of the plain uniforms, at the first one's place (every
// later declaration follows it, so each use still comes after its declaration).
std::string uniformBlock(const std::vector<std::string>& members) {
    std::string b = fmt::format("layout(std140, set = 0, binding = {}) uniform PlabUniforms {{\n", kUniformBlockBinding);
    for (const auto& m : members) b += "    " + m + "\n";
    return b + "};\n";
}

Rewritten rewrite(const ExpandedSource& src, const std::map<std::string, long>& defineValues,
                  const std::map<std::string, std::string>& defaults, ExportTarget target) {
    static const std::regex lineRe(R"(^\s*#\s*line\s+(\d+)\s+(\d+)\s*$)");
    static const std::regex uniformRe(
        R"(^(\s*)uniform\s+(bool|int|uint|float|vec[234]|ivec[234]|mat[234])\s+([A-Za-z_][A-Za-z0-9_]*)\s*;(.*)$)");
    static const std::regex anyUniformRe(R"(^\s*(layout\s*\([^)]*\)\s*)?uniform\s+([A-Za-z_][A-Za-z0-9_]*)\b.*$)");
    static const std::regex uniformBlockRe(R"(^\s*(layout\s*\([^)]*\)\s*)?uniform\s+[A-Za-z_][A-Za-z0-9_]*\s*\{.*$)");
    static const std::regex bindingRe(R"(^(\s*)layout\s*\(\s*binding\s*=)");
    static const std::regex varyingRe(R"(^(\s*)in\s+(vec[234]|float)\s+([A-Za-z_][A-Za-z0-9_]*)\s*;(.*)$)");
    const bool vulkan = target == ExportTarget::Vulkan;
    std::vector<std::string> blockMembers;
    size_t blockAt = std::string::npos;  // where in out.text the block goes
    int nextLocation = 0;
    ConditionalResolver cond;
    cond.values = defineValues;
    Rewritten out;
    std::istringstream lines(src.text);
    std::string line;
    std::smatch m;
    bool blank = false;  // collapse the blank runs dropped blocks leave
    auto put = [&](const std::string& l) {
        const bool isBlank = l.find_first_not_of(" \t") == std::string::npos;
        if (isBlank && blank) return;
        blank = isBlank;
        out.text += l;
        out.text += '\n';
    };
    while (std::getline(lines, line)) {
        if (std::regex_match(line, m, lineRe)) {
            // plab's source-index markers: a file's first line becomes a comment naming it.
            const size_t index = std::stoul(m[2].str());
            if (m[1].str() == "1" && cond.live() && index < src.files.size() && index > 0)
                put("// ---- shaders/" + src.files[index] + " ----");
            continue;
        }
        bool emit = false;
        if (cond.directive(line, emit)) {
            if (emit) put(line);
            continue;
        }
        if (!cond.live()) continue;
        if (std::regex_match(line, m, uniformRe)) {
            const auto it = defaults.find(m[3].str());
            if (it == defaults.end())
                throw ShaderSourceError(fmt::format(
                    "plab export: uniform {} {} has no default (add it to uniformDefaults in app/gl/shader_export.cpp)",
                    m[2].str(), m[3].str()));
            out.uniforms.push_back({m[2].str(), m[3].str(), it->second});
            if (vulkan) {
                if (blockAt == std::string::npos) blockAt = out.text.size();
                blockMembers.push_back(fmt::format("{} {};{}", m[2].str(), m[3].str(), m[4].str()));
                continue;
            }
            put(fmt::format("{}uniform {} {} = {};{}", m[1].str(), m[2].str(), m[3].str(), it->second, m[4].str()));
            continue;
        }
        if (vulkan && std::regex_match(line, m, varyingRe)) {
            put(fmt::format("{}layout(location = {}) in {} {};{}", m[1].str(), nextLocation++, m[2].str(), m[3].str(),
                            m[4].str()));
            continue;
        }
        if (std::regex_match(line, m, anyUniformRe)) {
            // Samplers and uniform blocks stay: the header lists their
            // bindings, the host binds them. Any other uniform needs a default.
            const std::string type = m[2].str();
            if (type.find("sampler") == std::string::npos && !std::regex_match(line, uniformBlockRe))
                throw ShaderSourceError("plab export: cannot give a default to: " + line);
            if (vulkan) {
                if (!std::regex_search(line, bindingRe))
                    throw ShaderSourceError("plab export: a Vulkan resource needs layout(binding = N): " + line);
                put(std::regex_replace(line, bindingRe, "$1layout(set = 0, binding =", std::regex_constants::format_first_only));
                continue;
            }
        }
        put(line);
    }
    if (!cond.stack.empty()) throw ShaderSourceError("plab export: unterminated #if in the expanded source");
    if (blockAt != std::string::npos) out.text.insert(blockAt, uniformBlock(blockMembers));
    return out;
}

// `const TechniqueParams uParams = TechniqueParams(...)`, the arguments in the struct's member order.
std::string paramsConstant(const std::string& structSource, const TechniqueParams& params) {
    static const std::regex memberRe(R"(^\s*(float|int|vec3)\s+([A-Za-z_][A-Za-z0-9_]*)\s*;.*$)");
    const std::map<std::string, std::string> values = paramValues(params);
    std::istringstream lines(structSource);
    std::string line, args, listing;
    std::smatch m;
    bool inStruct = false;
    while (std::getline(lines, line)) {
        if (line.find("struct TechniqueParams") != std::string::npos) inStruct = true;
        if (!inStruct) continue;
        if (line.find("};") != std::string::npos) break;
        if (!std::regex_match(line, m, memberRe)) continue;
        const auto it = values.find(m[2].str());
        if (it == values.end())
            throw ShaderSourceError("plab export: TechniqueParams member " + m[2].str() +
                                    " has no value (add it to paramValues in app/gl/shader_export.cpp)");
        if (!args.empty()) args += ",\n    ";
        args += it->second;
        listing += fmt::format("//   {} = {}\n", m[2].str(), it->second);
    }
    if (args.empty()) throw ShaderSourceError("plab export: no struct TechniqueParams in " + std::string(kParamsStructFile));
    return "// The technique parameters, baked in (the renderer's uniform block TechniqueParamsBlock):\n" + listing +
           "const TechniqueParams uParams = TechniqueParams(\n    " + args + ");\n";
}

std::string readStructSource(const std::string& shaderDir) {
    const ExpandedSource s = expandShader(shaderDir, std::string(kParamsStructFile), {});
    std::string text;
    std::istringstream lines(s.text);
    std::string line;
    while (std::getline(lines, line))
        if (line.rfind("#", 0) != 0) text += line + "\n";
    return text;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Header and assembly
// ----------------------------------------------------------------------------------------------

// The textures a variant's technique reads, one comment line each (both headers).
std::string textureLines(const ExportInput& in, const ShaderVariant& variant) {
    const unsigned structures = findTechnique(variant.technique) ? findTechnique(variant.technique)->structures : 0u;
    std::string h;
    if (variant.filteredReads)
        h += "//   8 uHeightMips     R32F, the height map with its box-filtered mip chain (Parallax Lab core/heightmap.h\n"
             "//                     heightMipChain), trilinear: filter_reads reads it at the footprint's LOD\n";
    if ((structures & kNeedsMaxPyramid) && in.structures2D)
        h += fmt::format(
            "//   3 uMaxPyramid     sampler2D RG32F, {} texels wide, nearest: every level of the max pyramid\n"
            "//                     (core/max_pyramid.h; each node's (max, min)) as one flat array, level 0 first,\n"
            "//                     each level row-major, node i at texel (i % {}, i / {}), the last row padded\n",
            kPyramidRowTexels, kPyramidRowTexels, kPyramidRowTexels);
    else if (structures & kNeedsMaxPyramid)
        h += "//   3 uMaxPyramid     samplerBuffer: a GL_TEXTURE_BUFFER of RG32F holding every level of the max pyramid\n"
             "//                     (core/max_pyramid.h; each node's (max, min)) row-major, level 0 first, one level\n"
             "//                     after another (level k is ceil(cells / 2^k) a side; the shader derives the layout)\n";
    if (structures & kNeedsConeMap)
        h += "//   4 uConeMap        R32F, one cone ratio per patch cell, nearest (core/cone_map.h)\n";
    if (structures & kNeedsDistanceVolume)
        h += "//   5 uDistanceMap    R32F 3D, trilinear, s and t wrapped as the map, r clamped (core/distance_volume.h)\n";
    return h;
}

std::string header(const ExportInput& in, const ShaderVariant& variant, const EffectSelection& selection,
                   const std::vector<ExportedUniform>& uniforms) {
    const bool vulkan = in.target == ExportTarget::Vulkan;
    const Preset& p = in.preset;
    std::vector<std::string> kept;
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect)) kept.emplace_back(info.name);
    if (selection.debug != DebugView::None) kept.emplace_back(debugViewName(selection.debug));
    std::string keptList;
    for (const auto& k : kept) keptList += (keptList.empty() ? "" : ", ") + k;
    const char* wrap = p.wrap == Wrap::Repeat ? "GL_REPEAT" : "GL_CLAMP_TO_EDGE";
    std::string h;
    h += vulkan ? "// Parallax Lab export (plab export, Vulkan GLSL 4.50: the source of --format spirv, hlsl, msl, glsl-es):\n"
                  "// one fragment shader, self-contained.\n"
                : "// Parallax Lab export (plab export, GLSL 4.50 core): one fragment shader, self-contained.\n";
    h += fmt::format("// Preset: {}\n// Technique: {}; effects kept: {} (variant key {:#07x}).\n", in.source,
                     techniqueName(variant.technique), keptList.empty() ? "none" : keptList, variant.key());
    h += "//\n// Conventions (Parallax Lab docs/design.md \"Units and spaces\"): texture space has u, v in texture\n"
         "// units (1.0 = one repeat of the map) and z out of the surface in the same units; the height map\n"
         "// h(u, v) is in [0, 1], 1 = highest, row 0 of the image is v = 0 (uploaded top row first); the\n"
         "// relief is z = heightScale * (h - referencePlane). The eye vector is taken to texture space by\n"
         "// M = [dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)], so dP/du and dP/dv must be the unnormalised\n"
         "// derivatives of the world position along u and v.\n";
    h += "//\n// Inputs (varyings from your vertex stage, world space):\n"
         "//   in vec3 vWorldPos;  in vec3 vNormal;  in vec2 vUv;  in vec3 vDpdu;  in vec3 vDpdv;\n";
    h += "//\n// Outputs: location 0 vec4 oColor (sRGB-encoded: write to an RGBA8 target without GL_FRAMEBUFFER_SRGB,\n"
         "//   or a debug view's raw value); locations 1-3 are plab's float targets (technique uv and To, E and\n"
         "//   steps, fetches and iterations), which may be left unattached.\n";
    if (variant.has(Effect::DepthOffset)) h += "//   gl_FragDepth: the relief's depth (depth_offset), for a depth test GL_LESS.\n";
    h += fmt::format(
        "//\n// Texture bindings{} (2D and 3D textures {} in s and t, linear filtering unless noted):\n"
        "//   0 uHeightMap      R32F {}x{}, no mipmaps (the technique reads LOD 0)\n"
        "//   1 uAlbedo         RGB, linear colour, mipmapped (GL_LINEAR_MIPMAP_LINEAR; read with textureGrad)\n",
        vulkan ? " (descriptor set 0, combined image samplers)" : "", wrap, in.mapWidth, in.mapHeight);
    if (variant.has(Effect::Lighting) && variant.normalMap)
        h += fmt::format(
            "//   6 uNormalMap      RGB32F, the normal map decoded to unit texture-space normals (u, v, z) by its\n"
            "//                     convention (Parallax Lab core/normal_map.h decodeNormalMap; this preset's: {}),\n"
            "//                     no mipmaps (lighting reads LOD 0 at the technique's uv)\n",
            in.preset.normalMap ? normalConventionName(in.preset.normalMap->convention) : "opengl");
    else if (variant.has(Effect::Lighting))
        h += "//   2 uHeightGradient RG32F, the same size: (dh/du, dh/dv) per uv unit at each texel centre, central\n"
             "//                     differences (Parallax Lab core/generators.h heightGradient), no mipmaps\n";
    h += textureLines(in, variant);
    h += "//   Samplers the variant does not read (other bindings) need nothing bound.\n";
    if (vulkan)
        h += fmt::format(
            "//\n// Uniforms: the technique parameters are the constant uParams below (baked in); the others are the\n"
            "// std140 block PlabUniforms at set 0, binding {} (offsets: the export's JSON side file), to be filled\n"
            "// with these values, the preset's (camera at the preset's render size):\n",
            kUniformBlockBinding);
    else
        h += "//\n// Uniforms: none need setting. The technique parameters are the constant uParams below (baked in);\n"
             "// every other uniform has the preset's value as its default (camera at the preset's render size):\n";
    for (const auto& u : uniforms) h += fmt::format("//   {} {} = {}\n", u.type, u.name, u.value);
    h += "// Set uEyePosition / uViewToEye (and uViewProjection with depth_offset) when the camera moves.\n";
    return h;
}

}  // namespace

std::string functionHeader(const ExportInput& in, const std::string& language, const std::string& signature) {
    const EffectSelection selection = selectEffects(in.preset);
    ShaderVariant variant = variantFor(in.preset.technique, selection);
    variant.structures2D = in.structures2D;
    const bool depth = variant.has(Effect::DepthOffset);
    const char* wrap = in.preset.wrap == Wrap::Repeat ? "repeat" : "clamp to edge";
    std::string h = fmt::format(
        "// Parallax Lab export (plab export --function, {}): the preset's technique as one function for\n"
        "// your own material. Preset: {}; technique: {} (variant key {:#07x}); parameters baked in (uParams).\n",
        language, in.source, techniqueName(variant.technique), variant.key());
    h += "//\n//   " +
         (signature.empty() ? fmt::format("vec2 plabShiftedUv(vec2 To, vec3 E, vec4 footprint{})", depth ? ", out float hitHeight" : "")
                            : signature) +
         "\n";
    if (language.rfind("MSL", 0) == 0)
        h += "//\n// MSL has no mutable globals or global resources: SPIRV-Cross passes plab's three private variables\n"
             "// (plabFetchCount, plabIterationCount: counters; plabHeightLod: set inside) as thread references\n"
             "// (pass locals) and the textures and samplers as parameters, as the signature shows.\n";
    h += "//\n// returns the uv to shade with (read albedo, normals, roughness there), where the eye ray meets the relief.\n"
         "//   To         the interpolated uv, texture units (1.0 = one repeat of the height map).\n"
         "//   E          the vector toward the eye in texture space: (u, v, z), u and v along the uv axes, z out of\n"
         "//              the surface in uv units; any length (normalised inside). From world space with\n"
         "//              E = plabToTextureSpace(dPdu, dPdv, normal, toEye) (in this file): dPdu, dPdv the\n"
         "//              unnormalised derivatives of the world position along u and v (not a unit tangent frame).\n"
         "//   footprint  (dFdx(To), dFdy(To)) (HLSL/MSL: ddx/ddy, dfdx/dfdy), uv per screen pixel, taken in uniform\n"
         "//              control flow; read only by the footprint limits (layers_per_px, maxmip_lod_px,\n"
         "//              filter_reads); pass zero to turn them off.\n";
    if (depth)
        h += "//   hitHeight  the hit's height z = heightScale * (h(uv) - referencePlane) above the polygon, uv units.\n"
             "//              For depth: the hit's world position is P + toEyeT * (hitHeight / E.z) with toEyeT =\n"
             "//              dPdu * E.x + dPdv * E.y + normalize(n) * sqrt(|dPdu| |dPdv|) * E.z; project it.\n";
    if (variant.technique == TechniqueKind::Flat && !depth) {
        h += "//\n// Textures it reads: none (flat returns To).\n";
    } else {
        h += fmt::format(
            "//\n// Textures it reads, declared above it at file scope under these names (bind yours there{}):\n"
            "//   0 uHeightMap      R32F {}x{}, {} in u and v, bilinear, no mipmaps (read at LOD 0); h in [0, 1],\n"
            "//                     1 = highest, image row 0 at v = 0\n",
            language.rfind("MSL", 0) == 0 ? "; in MSL, parameters" : "", in.mapWidth, in.mapHeight, wrap);
        h += textureLines(in, variant);
        h += "// plab export --data DIR writes each of them, with a manifest of bindings, formats and sizes.\n";
    }
    std::vector<std::string> others;
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect) && info.effect != Effect::DepthOffset) others.emplace_back(info.name);
    if (!others.empty()) {
        std::string list;
        for (const auto& o : others) list += (list.empty() ? "" : ", ") + o;
        h += fmt::format("// The preset's other effects ({}) are your material's: this function is the technique only.\n", list);
    }
    return h;
}

ExportInput exportInputFor(const Preset& preset, const HeightMap& heightMap, std::string source) {
    ExportInput in;
    in.preset = preset;
    const TechniqueSettings& t = preset.technique;
    in.params = techniqueParams(t, heightMap, preset.wrap, techniqueResources(t, heightMap, preset.wrap));
    in.mapWidth = heightMap.width();
    in.mapHeight = heightMap.height();
    in.source = std::move(source);
    return in;
}

std::string exportFragmentShader(const std::string& shaderDir, const ExportInput& input) {
    return exportShader(shaderDir, input).text;
}

ExportedShader exportShader(const std::string& shaderDir, const ExportInput& input) {
    const EffectSelection selection = selectEffects(input.preset);
    ShaderVariant variant = variantFor(input.preset.technique, selection);
    variant.structures2D = input.structures2D;
    // The block's file becomes the struct (included as before) and one constant of it.
    const SourceOverrides overrides{
        {std::string(kParamsFile), "#include \"" + std::string(kParamsStructFile) + "\"\n\n" +
                                       paramsConstant(readStructSource(shaderDir), input.params)}};
    std::vector<std::pair<std::string, std::string>> defines = variant.defines();
    if (input.function) defines.emplace_back("PLAB_EXPORT_HOST", input.target == ExportTarget::Vulkan ? "1" : "0");
    const ExpandedSource src =
        expandShader(shaderDir, input.function ? "export_function.frag" : "parallax.frag", defines, overrides);

    std::map<std::string, long> values;
    for (const auto& [name, value] : defines) {
        long n = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
        if (r.ec == std::errc() && r.ptr == value.data() + value.size()) values[name] = n;
    }
    const Rewritten body = rewrite(src, values, uniformDefaults(input.preset), input.target);

    // #version first, then the header, then the rest (the define preamble included). A GLSL
    // function export is a chunk for the includer's shader: no #version of its own.
    const size_t firstLine = body.text.find('\n');
    if (input.function && input.target == ExportTarget::OpenGl)
        return {functionHeader(input, "GLSL 4.50: include it after your #version 450") + body.text.substr(firstLine + 1),
                body.uniforms};
    if (input.function) return {body.text, body.uniforms};  // compiled, translated, then given its header
    return {body.text.substr(0, firstLine + 1) + header(input, variant, selection, body.uniforms) +
                body.text.substr(firstLine + 1),
            body.uniforms};
}

}  // namespace plab
