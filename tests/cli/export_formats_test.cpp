// `plab export --format glsl-es|spirv|hlsl|msl` checked by the compilers, every shipped preset
// (presets/ and its sub-folders), in-process where a library can do it: the SPIR-V passes
// `spirv-val --target-env vulkan1.0` (the tool, one process per file); the HLSL compiles again
// through glslang's HLSL front end (and its SPIR-V back end); the GLSL ES passes glslang as
// `#version 300 es`; MSL (no Metal compiler on Debian) is only what SPIRV-Cross produced without
// error, and it must name the documented inputs. In every translated text the names the side file
// lists (samplers, varyings, outputs, block members) appear as they are, never as `_123` renames.
// `glsl` is tests/gl/export_test.cpp's. Then the command end to end: the side file, refusals.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/effects.h"
#include "io/scene_io.h"
#include "run_command.h"
#include "shader_copies.h"
#include "test_paths.h"
#include "translate/export_formats.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> shippedPresets() {  // as replay lists them: every *.json under presets/
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(PLAB_SOURCE_DIR) / "presets"))
        if (e.path().extension() == ".json") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

size_t lineCount(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

bool hasWord(const std::string& text, const std::string& word) {
    return std::regex_search(text, std::regex("\\b" + word + "\\b"));
}

// The names a host binds or feeds, as the side file lists them, appear in `text` under their own
// name (HLSL prefixes the block's members with its instance: plab_uEyePosition), and no
// `_N_name` or `_N` stands for them.
void expectDocumentedNames(const std::string& text, const nlohmann::json& layout, const std::string& what) {
    std::vector<std::string> names;
    for (const auto& b : layout["descriptor_bindings"]) names.push_back(b["name"]);
    for (const auto& v : layout["inputs"]) names.push_back(v["name"]);
    for (const auto& v : layout["outputs"]) names.push_back(v["name"]);
    for (const auto& block : layout["uniform_blocks"])
        for (const auto& m : block["members"]) names.push_back(m["name"]);
    EXPECT_GE(names.size(), 12u) << what;
    for (const std::string& n : names) {
        EXPECT_TRUE(hasWord(text, n) || hasWord(text, "plab_" + n)) << what << ": " << n << " not named";
        EXPECT_FALSE(std::regex_search(text, std::regex("\\b_[0-9]+_" + n + "\\b"))) << what << ": " << n << " renamed";
    }
    EXPECT_TRUE(hasWord(text, "uParams") || text.find("TechniqueParams(") != std::string::npos ||
                text.find("TechniqueParams{") != std::string::npos)
        << what << ": the baked parameters lost their name";
}

TEST(ExportFormats, EveryShippedPresetInEveryFormatPassesItsCompiler) {
    ASSERT_EQ(std::system("spirv-val --version > /dev/null 2>&1"), 0) << "spirv-val (spirv-tools) not installed";
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = scratchDir("export-formats", "all");
    const std::string shaders = std::string(PLAB_SOURCE_DIR) + "/shaders";
    std::vector<fs::path> spirvFiles;
    int checked = 0;
    for (const fs::path& preset : shippedPresets()) {
        SCOPED_TRACE(preset.string());
        const LoadedScene scene = loadScene(preset.string());
        const ExportInput input = exportInputFor(scene.preset, scene.heightMap, preset.string());
        for (const ExportFormatInfo& format : kExportFormats) {
            if (format.format == ExportFormat::Glsl) continue;
            const std::string what = preset.stem().string() + " " + format.name;
            FormatOutput out;
            try {
                out = exportInFormat(shaders, input, format);
            } catch (const std::exception& e) {
                ADD_FAILURE() << what << ": " << e.what();
                continue;
            }
            ASSERT_TRUE(out.layout) << what;
            const nlohmann::json layout = nlohmann::json::parse(*out.layout);
            EXPECT_EQ(layout["format"], format.name);
            EXPECT_EQ(layout["uniform_blocks"].size(), 1u) << what;
            EXPECT_EQ(layout["uniform_blocks"][0]["name"], "PlabUniforms") << what;
            EXPECT_EQ(layout["uniform_blocks"][0]["binding"], kUniformBlockBinding) << what;
            for (const auto& m : layout["uniform_blocks"][0]["members"]) EXPECT_TRUE(m.contains("default")) << what << m;
            // What the variant reads, no more: the albedo always, the height map for every
            // technique but flat, a structure only for its technique.
            std::set<std::string> bound;
            for (const auto& b : layout["descriptor_bindings"]) bound.insert(b["name"].get<std::string>());
            const TechniqueKind kind = scene.preset.technique.sanitized().kind;
            EXPECT_TRUE(bound.count("uAlbedo")) << what;
            if (kind != TechniqueKind::Flat) {
                EXPECT_TRUE(bound.count("uHeightMap")) << what;
            }
            EXPECT_EQ(bound.count("uMaxPyramid"), kind == TechniqueKind::Maxmip ? 1u : 0u) << what;
            EXPECT_EQ(bound.count("uConeMap"), kind == TechniqueKind::Cone ? 1u : 0u) << what;
            EXPECT_EQ(bound.count("uDistanceMap"), kind == TechniqueKind::Distance ? 1u : 0u) << what;
            EXPECT_EQ(layout["inputs"].size(), 5u) << what;
            switch (format.format) {
                case ExportFormat::Spirv: {
                    const fs::path file = dir / (preset.stem().string() + ".spv");
                    std::ofstream(file, std::ios::binary) << out.bytes;
                    spirvFiles.push_back(file);
                    break;
                }
                case ExportFormat::Hlsl:
                    EXPECT_EQ(frontEndErrors(out.bytes, FrontEnd::Hlsl), std::nullopt) << what;
                    expectDocumentedNames(out.bytes, layout, what);
                    break;
                case ExportFormat::GlslEs:
                    EXPECT_NE(out.bytes.find("#version 300 es\n"), std::string::npos) << what;
                    EXPECT_EQ(frontEndErrors(out.bytes, FrontEnd::GlslEs), std::nullopt) << what;
                    expectDocumentedNames(out.bytes, layout, what);
                    break;
                case ExportFormat::Msl:
                    EXPECT_NE(out.bytes.find("fragment main0_out main0("), std::string::npos) << what;
                    expectDocumentedNames(out.bytes, layout, what);
                    break;
                case ExportFormat::Glsl: break;
            }
            ++checked;
        }
    }
    ASSERT_GE(spirvFiles.size(), 20u);
    for (const fs::path& f : spirvFiles) {
        const CommandOutput r = runCommand("spirv-val --target-env vulkan1.0 " + f.string());
        EXPECT_EQ(r.status, 0) << f << ": " << r.out;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[export-formats] %zu presets, %d exports checked (spirv-val, glslang HLSL and ES 3.00, MSL names) in %.1f s\n",
                spirvFiles.size(), checked, seconds);
}

// The GLSL ES export of maxmip and distance is the structures-2D variant; the other formats read
// the buffer texture and gather as the renderer does.
TEST(ExportFormats, GlslEsReadsThePyramidFromA2DTexture) {
    const std::string shaders = std::string(PLAB_SOURCE_DIR) + "/shaders";
    const LoadedScene scene = loadScene(presetPath("maxmip_pillars.json"));
    const ExportInput input = exportInputFor(scene.preset, scene.heightMap, "p");
    const std::string es = exportInFormat(shaders, input, *findExportFormat("glsl-es")).bytes;
    EXPECT_NE(es.find("uniform highp sampler2D uMaxPyramid;"), std::string::npos);
    EXPECT_FALSE(hasWord(es, "textureGather"));
    EXPECT_TRUE(hasWord(es, "texelFetch"));
    const nlohmann::json layout = nlohmann::json::parse(*exportInFormat(shaders, input, *findExportFormat("spirv")).layout);
    bool buffer = false;
    for (const auto& b : layout["descriptor_bindings"])
        if (b["name"] == "uMaxPyramid")
            buffer = b["binding"] == 3 && b["set"] == 0 && b["descriptor_type"] == "uniform_texel_buffer";
    EXPECT_TRUE(buffer) << layout["descriptor_bindings"];
}

// ------------------------------------------------------------------------------------------------
// --function: the technique as plabShiftedUv inside a caller's host shader
// ------------------------------------------------------------------------------------------------

// A minimal caller of the function in each language: its own version line, stage inputs and
// output, E through the file's plabToTextureSpace, the footprint from its own derivatives.
// The texture parameters of the header's signature, up to the first plain one (To): (type, name).
std::vector<std::pair<std::string, std::string>> textureParams(const std::string& chunk) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(chunk, m, std::regex(R"(//   \w+ plabShiftedUv\(([^)]*)\))")));
    std::vector<std::pair<std::string, std::string>> out;
    const std::string list = m[1].str();
    static const std::regex param(R"(\s*([^,]*\S)\s+(\w+)\s*(,|$))");
    for (std::sregex_iterator it(list.begin(), list.end(), param), end; it != end; ++it) {
        if ((*it)[2].str() == "To") break;
        out.emplace_back((*it)[1].str(), (*it)[2].str());
    }
    return out;
}

std::string functionHost(const std::string& chunk, ExportFormat format, bool depth) {
    const std::string hit = depth ? ", hitHeight" : "";
    std::string declarations, args;  // the caller's own textures, passed as the first parameters
    for (const auto& [type, name] : textureParams(chunk)) {
        declarations += (format == ExportFormat::Hlsl ? "" : "uniform ") + type + " " + name + ";\n";
        args += name + ", ";
    }
    switch (format) {
        case ExportFormat::Glsl:
        case ExportFormat::GlslEs:
            return std::string(format == ExportFormat::Glsl ? "#version 450 core\n" : "#version 300 es\nprecision highp float;\n") +
                   chunk + declarations +
                   "in vec2 vUv;\nin vec3 vDpdu;\nin vec3 vDpdv;\nin vec3 vNormal;\nin vec3 vToEye;\nout vec4 oColor;\n"
                   "void main() {\n    float hitHeight = 0.0;\n"
                   "    vec3 E = plabToTextureSpace(vDpdu, vDpdv, vNormal, vToEye);\n"
                   "    vec2 uv = plabShiftedUv(" + args + "vUv, E, vec4(dFdx(vUv), dFdy(vUv))" + hit + ");\n"
                   "    oColor = vec4(uv, hitHeight, 1.0);\n}\n";
        case ExportFormat::Hlsl:
            return chunk + declarations +
                   "float4 main(float2 uv : TEXCOORD0, float3 dPdu : TEXCOORD1, float3 dPdv : TEXCOORD2, float3 n : TEXCOORD3,\n"
                   "            float3 toEye : TEXCOORD4) : SV_Target {\n    float hitHeight = 0.0;\n"
                   "    float3 E = plabToTextureSpace(dPdu, dPdv, n, toEye);\n"
                   "    float2 shifted = plabShiftedUv(" + args + "uv, E, float4(ddx(uv), ddy(uv))" + hit + ");\n"
                   "    return float4(shifted, hitHeight, 1.0);\n}\n";
        default: return chunk;
    }
}

// Every shipped preset's function in glsl, glsl-es and hlsl compiles inside that host (glslang's
// GLSL, ES 3.00 and HLSL front ends; the HLSL through its SPIR-V back end too); MSL (no compiler
// here) declares the function. No entry point of the exporter's own host is left, and the only
// textures declared are the ones the technique reads (pom: the height map alone).
TEST(ExportFormats, EveryShippedPresetsFunctionCompilesInAHostShader) {
    const std::string shaders = std::string(PLAB_SOURCE_DIR) + "/shaders";
    static const std::regex leftover(R"(\b(plabHost\w*|SPIRV_Cross_Input|SPIRV_Cross_Output|frag_main|main0\w*)\b|\bmain\s*\()");
    int checked = 0;
    for (const fs::path& preset : shippedPresets()) {
        const LoadedScene scene = loadScene(preset.string());
        const ExportInput input = exportInputFor(scene.preset, scene.heightMap, preset.string());
        const bool depth = selectEffects(scene.preset).has(Effect::DepthOffset);
        const TechniqueKind kind = scene.preset.technique.sanitized().kind;
        for (const ExportFormatInfo& format : kExportFormats) {
            if (format.format == ExportFormat::Spirv) continue;
            const std::string what = preset.stem().string() + " --function " + format.name;
            std::string chunk;
            try {
                chunk = exportFunctionInFormat(shaders, input, format).bytes;
            } catch (const std::exception& e) {
                ADD_FAILURE() << what << ": " << e.what();
                continue;
            }
            size_t headerEnd = 0;  // past the header: its leading comment lines
            while (chunk.compare(headerEnd, 2, "//") == 0) headerEnd = chunk.find('\n', headerEnd) + 1;
            const std::string code = chunk.substr(headerEnd);
            EXPECT_FALSE(std::regex_search(code, leftover)) << what;
            EXPECT_TRUE(hasWord(code, "plabShiftedUv")) << what;
            EXPECT_TRUE(hasWord(code, "plabToTextureSpace")) << what;
            EXPECT_EQ(hasWord(code, "uHeightMap"), kind != TechniqueKind::Flat || depth) << what;  // flat reads none
            if (kind == TechniqueKind::Pom) {
                for (const char* unused : {"uMaxPyramid", "uConeMap", "uDistanceMap", "uAlbedo"}) {
                    EXPECT_FALSE(hasWord(code, unused)) << what << ": declares " << unused;
                }
            }
            // The textures are parameters: none at file scope (GLSL: uniform samplers; HLSL: Texture
            // or SamplerState globals; MSL has no globals anyway).
            EXPECT_FALSE(std::regex_search(code, std::regex(R"((^|\n)\s*(layout\([^)]*\)\s*)?uniform\s+(highp\s+)?\w*sampler)"))) << what;
            EXPECT_FALSE(std::regex_search(code, std::regex(R"((^|\n)(Texture\w*|Buffer|SamplerState)\b)"))) << what;
            const auto textures = textureParams(chunk);
            if (kind != TechniqueKind::Flat || depth) {
                EXPECT_FALSE(textures.empty()) << what;
                EXPECT_TRUE(!textures.empty() && textures[0].second.find("uHeightMap") != std::string::npos) << what;
            }
            const std::string host = functionHost(chunk, format.format, depth);
            switch (format.format) {
                case ExportFormat::Glsl:
                case ExportFormat::GlslEs:
                    EXPECT_EQ(frontEndErrors(host, FrontEnd::GlslEs), std::nullopt) << what << "\n" << host.substr(0, 200);
                    break;
                case ExportFormat::Hlsl: EXPECT_EQ(frontEndErrors(host, FrontEnd::Hlsl), std::nullopt) << what; break;
                case ExportFormat::Msl:
                    EXPECT_TRUE(std::regex_search(code, std::regex(R"(\nfloat2 plabShiftedUv\()"))) << what;
                    if (kind != TechniqueKind::Flat || depth) {
                        EXPECT_TRUE(hasWord(chunk.substr(0, headerEnd), "uHeightMap")) << what;
                    }
                    break;
                case ExportFormat::Spirv: break;
            }
            ++checked;
        }
    }
    EXPECT_GE(checked, 80);
}

// The function export's rewriting on GLSL forms the shipped shaders do not use yet, in a shader
// directory of the test's own: a prototype, a `(void)` list, a comment and a preprocessor line
// between a list and its body, and a #define'd name that is #undef'd again. Each function reading
// the map takes it as its parameter (prototype too), and the chunk still compiles in a host in
// glsl, glsl-es and hlsl.
TEST(ExportFormats, FunctionRewritingTakesPrototypesVoidListsAndCommentsBeforeBodies) {
    const fs::path dir = scratchDir("export-formats", "function-forms");
    const fs::path shaders = dir / "shaders";
    fs::copy(fs::path(PLAB_SOURCE_DIR) / "shaders", shaders, fs::copy_options::recursive);
    const fs::path file = shaders / "export_function.frag";
    std::string text = readFileText(file);
    const std::string before = "#if PLAB_EFFECT_DEPTH_OFFSET\nvec2 plabShiftedUv(";
    const std::string ret = "    return uv;\n}";
    ASSERT_NE(text.find(before), std::string::npos) << "export_function.frag changed: update this test";
    ASSERT_NE(text.find(ret), std::string::npos);
    text.insert(text.find(ret), "    uv += 0.0f * plabTestProbe();\n");
    text.insert(text.find(before),
                "#define PLAB_TEST_2 2\n#undef PLAB_TEST_2\n"
                "#if PLAB_TEST_2\nfloat plabTestGone() { return 1.0f; }\n#endif\n"
                "float plabTestProbe(void);\n"
                "float plabTestRead() // a comment (with a { brace ) between the list and the body\n"
                "#if 1\n#endif\n"
                "{\n    return heightAt(vec2(0.5f));\n}\n"
                "float plabTestProbe( void ) { return plabTestRead(); }\n\n");
    std::ofstream(file) << text;
    const LoadedScene scene = loadScene(presetPath("default.json"));
    const ExportInput input = exportInputFor(scene.preset, scene.heightMap, "p");
    for (const char* name : {"glsl", "glsl-es", "hlsl"}) {
        const ExportFormatInfo& format = *findExportFormat(name);
        std::string chunk;
        try {
            chunk = exportFunctionInFormat(shaders.string(), input, format).bytes;
        } catch (const std::exception& e) {
            ADD_FAILURE() << name << ": " << e.what();
            continue;
        }
        if (format.format == ExportFormat::Glsl) {
            EXPECT_NE(chunk.find("float plabTestProbe(sampler2D uHeightMap);"), std::string::npos) << chunk.substr(0, 4000);
            EXPECT_NE(chunk.find("float plabTestProbe(sampler2D uHeightMap) { return plabTestRead(uHeightMap); }"),
                      std::string::npos);
            EXPECT_NE(chunk.find("float plabTestRead(sampler2D uHeightMap)"), std::string::npos);
        }
        const std::string host = functionHost(chunk, format.format, false);
        EXPECT_EQ(frontEndErrors(host, format.format == ExportFormat::Hlsl ? FrontEnd::Hlsl : FrontEnd::GlslEs), std::nullopt)
            << name;
    }
}

TEST(CliExportFormats, FunctionIsWrittenAndSpirvRefused) {
    const fs::path dir = scratchDir("export-formats", "function");
    const fs::path out = dir / "pom_function.hlsl";
    fs::remove(out);
    const auto r = runPlab("export " + presetPath("default.json") + " -o " + out.string() + " --format hlsl --function");
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string text = readFileText(out);
    EXPECT_NE(text.find("//   float2 plabShiftedUv(Texture2D<float4> uHeightMap, SamplerState _uHeightMap_sampler, float2 To, "
                        "float3 E, float4 footprint)\n"),
              std::string::npos)
        << text.substr(0, 800);
    EXPECT_FALSE(fs::exists(out.string() + ".json")) << "a function export has no side file";
    const fs::path spv = dir / "f.spv";
    const auto refused = runPlab("export " + presetPath("default.json") + " -o " + spv.string() + " --format spirv --function");
    EXPECT_EQ(refused.status, 2) << refused.out;
    EXPECT_EQ(lineCount(refused.out), 1u) << refused.out;
    EXPECT_NE(refused.out.find("SPIR-V has no free function"), std::string::npos) << refused.out;
    EXPECT_FALSE(fs::exists(spv));
}

TEST(CliExportFormats, WritesTheBinaryAndItsSideFile) {
    const fs::path dir = scratchDir("export-formats", "cli");
    const fs::path out = dir / "pom.spv";
    const auto r = runPlab("export " + presetPath("default.json") + " -o " + out.string() + " --format spirv");
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string bytes = readFileText(out);
    ASSERT_GE(bytes.size(), 20u);
    EXPECT_EQ(bytes.substr(0, 4), std::string("\x03\x02\x23\x07", 4));  // SPIR-V's magic, little-endian
    const nlohmann::json layout = nlohmann::json::parse(readFileText(out.string() + ".json"));
    EXPECT_EQ(layout["plab_export_layout"], 1);
    EXPECT_EQ(layout["technique"], "pom");
    const auto& members = layout["uniform_blocks"][0]["members"];
    ASSERT_GE(members.size(), 3u);
    EXPECT_EQ(members[0]["name"], "uEyePosition");
    EXPECT_EQ(members[0]["offset"], 0);
    EXPECT_EQ(members[0]["type"], "vec3");
    EXPECT_EQ(members[0]["default"].size(), 3u);
    EXPECT_EQ(members[1]["offset"], 16);  // std140: a vec3 takes 16 bytes' alignment

    const auto hlsl = runPlab("export " + presetPath("default.json") + " -o " + (dir / "pom.hlsl").string() + " --format hlsl");
    ASSERT_EQ(hlsl.status, 0) << hlsl.out;
    EXPECT_NE(readFileText(dir / "pom.hlsl").find("cbuffer PlabUniforms : register(b7)"), std::string::npos);

    // The side file is never the preset either.
    fs::copy_file(presetPath("default.json"), dir / "p.json.json", fs::copy_options::overwrite_existing);
    const std::string before = readFileText(dir / "p.json.json");
    const auto same = runPlab("export " + (dir / "p.json.json").string() + " -o " + (dir / "p.json").string() +
                              " --format msl");
    EXPECT_EQ(same.status, 2) << same.out;
    EXPECT_EQ(lineCount(same.out), 1u) << same.out;
    EXPECT_EQ(readFileText(dir / "p.json.json"), before);
    EXPECT_FALSE(fs::exists(dir / "p.json"));
}

// A variant a format cannot express (here a shader directory whose structures-2D branch gathers
// again): one line naming the feature, exit 2, nothing written.
TEST(CliExportFormats, AFeatureTheFormatLacksIsRefusedInOneLine) {
    const fs::path dir = scratchDir("export-formats", "refused");
    const fs::path shaders = dir / "shaders";
    fs::remove_all(shaders);
    fs::copy(fs::path(PLAB_SOURCE_DIR) / "shaders", shaders, fs::copy_options::recursive);
    const fs::path structures = shaders / "common" / "structures.glsl";
    std::string text = readFileText(structures);
    const std::string fetch = "    return vec4(texelFetch(uHeightMap, ivec2(i0.x, i1.y), 0).r,";
    const size_t at = text.find(fetch);
    ASSERT_NE(at, std::string::npos) << "structures.glsl changed: update this test";
    text.insert(at, "    if (n.x < 0) return textureGather(uHeightMap, vec2(0.5f), 0);\n");
    std::ofstream(structures) << text;
    const fs::path out = dir / "m.frag";
    const auto r = runPlab("--shaders " + shaders.string() + " export " + presetPath("maxmip_pillars.json") + " -o " +
                           out.string() + " --format glsl-es");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(lineCount(r.out), 1u) << r.out;
    EXPECT_NE(r.out.find("--format glsl-es: the maxmip variant uses textureGather"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".json"));
}

}  // namespace
}  // namespace plab::test
