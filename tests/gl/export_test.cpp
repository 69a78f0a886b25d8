// `plab export` (gl/shader_export.h): every shipped preset's exported shader is plain GLSL 4.50
// (no #include, no #line, no unset uniform) that glslangValidator accepts on its own (one batch
// run), and a minimal harness that knows nothing but the exported file and what its header lists
// (its own vertex shader, the varyings, the texture bindings, plain GL uploads of the core's maps
// and structures) draws the picture Renderer draws for the same preset, within replay's
// same-renderer tolerance (one 8-bit step, 1.5/255, app/cli/cmd_replay.cpp). Failing pictures are
// left under PLAB_TEST_OUTPUT_DIR/export/.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <glm/gtc/type_ptr.hpp>

#include "core/camera.h"
#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/generators.h"
#include "core/max_pyramid.h"
#include "core/mesh.h"
#include "core/technique.h"
#include "core/variant.h"
#include "gl/renderer.h"
#include "gl/shader_export.h"
#include "gl_fixture.h"
#include "io/image_io.h"
#include "io/scene_io.h"
#include "test_paths.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

constexpr double kSameRendererMaxError = 1.5 / 255.0;  // replay on the recording renderer
constexpr glm::ivec2 kHarnessSize{128, 128};           // smaller than the presets': the same pixels agree

std::string shaderRoot() { return std::string(PLAB_SOURCE_DIR) + "/shaders"; }

std::vector<fs::path> shippedPresets() {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(PLAB_SOURCE_DIR) / "presets"))
        if (e.path().extension() == ".json") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::string exportOf(const LoadedScene& scene, const std::string& source) {
    return exportFragmentShader(shaderRoot(), exportInputFor(scene.preset, scene.heightMap, source));
}

// ------------------------------------------------------------------------------------------------
// Text and glslang
// ------------------------------------------------------------------------------------------------

TEST(Export, EveryShippedPresetIsPlainGlslThatGlslangAccepts) {
    const fs::path dir = scratchDir("export", "glslang");
    std::vector<fs::path> files;
    static const std::regex unsetUniform(R"(^\s*uniform\s+(bool|int|float|vec\d|mat\d)\s+\w+\s*;)");
    static const std::regex plabDirective(R"(^\s*#\s*(include|line)\b)");  // comments may name them
    for (const fs::path& preset : shippedPresets()) {
        SCOPED_TRACE(preset.string());
        const LoadedScene scene = loadScene(preset.string());
        const std::string text = exportOf(scene, preset.string());
        EXPECT_EQ(text.rfind("#version 450 core\n", 0), 0u);
        std::istringstream lines(text);
        std::string line;
        while (std::getline(lines, line)) {
            EXPECT_FALSE(std::regex_search(line, plabDirective)) << line;
            EXPECT_FALSE(std::regex_search(line, unsetUniform)) << "uniform without a default: " << line;
            EXPECT_EQ(line.find("TechniqueParamsBlock {"), std::string::npos) << line;
        }
        EXPECT_NE(text.find("const TechniqueParams uParams = TechniqueParams("), std::string::npos);
        EXPECT_NE(text.find("// Texture bindings"), std::string::npos);
        EXPECT_NE(text.find(std::string("// Technique: ") + techniqueName(scene.preset.technique.kind)), std::string::npos);
        const fs::path file = dir / (preset.stem().string() + ".frag");
        std::ofstream(file) << text;
        files.push_back(file);
    }
    ASSERT_GE(files.size(), 20u);
    std::string cmd = "glslangValidator";
    for (const auto& f : files) {
        cmd += ' ';  // appended, not "literal" + string (GCC 12's -Wrestrict false positive)
        cmd += f.string();
    }
    const fs::path log = dir / "glslang.log";
    cmd += " > ";
    cmd += log.string();
    cmd += " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << readFile(log);
    EXPECT_EQ(readFile(log).find("ERROR"), std::string::npos) << readFile(log);
}

// maxmip's export holds the walk its map takes and nothing of the other's conditional code
// (PLAB_POW2_REPEAT, resolved by the exporter's #if reader, `!NAME` included): the repeat 256^2
// pillars call the power-of-two walk, the same preset clamped does not.
TEST(Export, MaxmipHoldsTheWalkItsMapTakes) {
    LoadedScene scene = loadScene(presetPath("maxmip_pillars.json"));
    ASSERT_EQ(scene.preset.wrap, Wrap::Repeat);
    const std::string pow2 = exportOf(scene, "p");
    EXPECT_NE(pow2.find("#define PLAB_POW2_REPEAT 1"), std::string::npos);
    EXPECT_NE(pow2.find("return plabMaxmipWalkPow2("), std::string::npos);
    EXPECT_EQ(pow2.find("PLAB_POW2_REPEAT ||"), std::string::npos);
    EXPECT_EQ(pow2.find("|| !PLAB_POW2_REPEAT"), std::string::npos);
    EXPECT_EQ(pow2.find("int next = plabMaxmipMove("), std::string::npos) << "the general walk is gone";
    scene.preset.wrap = Wrap::Clamp;
    const std::string clamp = exportOf(scene, "p");
    EXPECT_NE(clamp.find("#define PLAB_POW2_REPEAT 0"), std::string::npos);
    EXPECT_EQ(clamp.find("return plabMaxmipWalkPow2("), std::string::npos);
    EXPECT_EQ(clamp.find("|| !PLAB_POW2_REPEAT"), std::string::npos);
    EXPECT_NE(clamp.find("int next = plabMaxmipMove("), std::string::npos);
}

TEST(Export, ParametersAreTheRenderersAndUnkeptEffectsAreGone) {
    const LoadedScene scene = loadScene(presetPath("effect_self_shadow.json"));
    const std::string text = exportOf(scene, "p");
    const TechniqueParams p = exportInputFor(scene.preset, scene.heightMap, "p").params;
    // The listing names each member with the renderer's value (shortest round-trip decimal).
    EXPECT_NE(text.find("//   maxSteps = " + std::to_string(p.maxSteps) + "\n"), std::string::npos);
    EXPECT_NE(text.find("//   mapWidth = " + std::to_string(scene.heightMap.width()) + "\n"), std::string::npos);
    EXPECT_NE(text.find("plabSelfShadow"), std::string::npos);
    EXPECT_NE(text.find("uniform int uShadowSteps = 16;"), std::string::npos);
    // Not kept in this preset: no code left for them, not merely #if'd out.
    EXPECT_EQ(text.find("plabDepthOffset"), std::string::npos);
    EXPECT_EQ(text.find("plabDebugColor"), std::string::npos);
    EXPECT_FALSE(std::regex_search(text, std::regex(R"((^|\n)\s*#\s*if\s+PLAB_EFFECT)"))) << "an unresolved variant #if";
}

// The header lists what main's variants read beyond units 0-2: the normal map at unit 6 (and then
// no height gradient), and maxmip's buffer texture with its layout block at binding 1.
TEST(Export, HeaderListsNormalMapAndPyramidBindings) {
    const LoadedScene tiles = loadScene(presetPath("normal_map_tiles.json"));
    ASSERT_TRUE(variantForPreset(tiles.preset).normalMap);
    const std::string lit = exportOf(tiles, "p");
    EXPECT_NE(lit.find("//   6 uNormalMap "), std::string::npos);
    EXPECT_EQ(lit.find("//   2 uHeightGradient "), std::string::npos);
    EXPECT_NE(lit.find("uniform sampler2D uNormalMap"), std::string::npos);

    LoadedScene maxmip = loadScene(presetPath("default.json"));
    maxmip.preset.technique.kind = TechniqueKind::Maxmip;
    const std::string text = exportOf(maxmip, "p");
    EXPECT_NE(text.find("//   3 uMaxPyramid     samplerBuffer"), std::string::npos);
    EXPECT_EQ(text.find("MaxPyramidLayoutBlock"), std::string::npos);  // the layout follows from the sizes
}

// ------------------------------------------------------------------------------------------------
// The harness: the exported file, its own vertex stage, the bindings the header lists
// ------------------------------------------------------------------------------------------------

constexpr const char* kHarnessVertex = R"(#version 450 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec3 aDpdu;
layout(location = 4) in vec3 aDpdv;
uniform mat4 uHarnessViewProjection;
out vec3 vWorldPos;
out vec3 vNormal;
out vec2 vUv;
out vec3 vDpdu;
out vec3 vDpdv;
void main() {
    vWorldPos = aPosition;
    vNormal = aNormal;
    vUv = aUv;
    vDpdu = aDpdu;
    vDpdv = aDpdv;
    gl_Position = uHarnessViewProjection * vec4(aPosition, 1.0);
}
)";

GLuint compile(GLenum stage, const std::string& text) {
    const GLuint s = glCreateShader(stage);
    const char* src = text.c_str();
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        ADD_FAILURE() << "compile: " << log;
    }
    return s;
}

GLuint texture2D(int w, int h, GLenum format, GLenum layout, const float* data, Wrap wrap, bool mipmaps) {
    GLuint tex = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    const GLsizei levels = mipmaps ? GLsizei(std::floor(std::log2(std::max(w, h)))) + 1 : 1;
    glTextureStorage2D(tex, levels, format, w, h);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(tex, 0, 0, 0, w, h, layout, GL_FLOAT, data);
    const GLint mode = wrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTextureParameteri(tex, GL_TEXTURE_WRAP_S, mode);
    glTextureParameteri(tex, GL_TEXTURE_WRAP_T, mode);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    if (mipmaps) glGenerateTextureMipmap(tex);
    return tex;
}

// Draws `scene` with the exported fragment shader; the RGB picture, row 0 at the top. `colorFormat`:
// the colour target's (GL_RGBA32F for the function export's uv).
Image harnessRender(const LoadedScene& scene, const std::string& fragment, GLenum colorFormat = GL_RGBA8) {
    const Preset& p = scene.preset;
    const GLuint vs = compile(GL_VERTEX_SHADER, kHarnessVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    const GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    GLint linked = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &linked);
    EXPECT_TRUE(linked);

    // Bindings 0-2 and the technique's structure, as the header lists them.
    const HeightMap& map = scene.heightMap;
    std::vector<GLuint> textures;
    textures.push_back(texture2D(map.width(), map.height(), GL_R32F, GL_RED, map.texels().data(), p.wrap, false));
    textures.push_back(texture2D(scene.albedo.width, scene.albedo.height, GL_RGB32F, GL_RGB,
                                 scene.albedo.pixels.data(), p.wrap, true));
    const Image gradient = heightGradient(map, p.wrap);
    textures.push_back(texture2D(gradient.width, gradient.height, GL_RG32F, GL_RG, gradient.pixels.data(), p.wrap, false));
    for (GLuint unit = 0; unit < 3; ++unit) glBindTextureUnit(unit, textures[unit]);
    // The decoded normal map at unit 6 (loadScene decodes it: core/normal_map.h), level 0 only.
    if (p.normalMap) {
        const Image& n = scene.normalMap;
        EXPECT_EQ(n.channels, 3);
        textures.push_back(texture2D(n.width, n.height, GL_RGB32F, GL_RGB, n.pixels.data(), p.wrap, false));
        glBindTextureUnit(6, textures.back());
    }
    const TechniqueResources r = techniqueResources(p.technique, map, p.wrap);
    // The max pyramid as the header lists it: one RG32F buffer texture of each node's (max, min),
    // every level row-major one after another (unit 3); the shader derives where each level starts.
    std::vector<GLuint> pyramidBuffers;
    if (r.pyramid) {
        std::vector<float> texels;
        for (int k = 0; k < r.pyramid->levelCount(); ++k) {
            const MaxPyramid::Level& l = r.pyramid->level(k);
            for (size_t i = 0; i < l.maxHeight.size(); ++i) {
                texels.push_back(l.maxHeight[i]);
                texels.push_back(l.minHeight[i]);
            }
        }
        GLuint buf = 0, tex = 0;
        glCreateBuffers(1, &buf);
        glNamedBufferStorage(buf, GLsizeiptr(texels.size() * sizeof(float)), texels.data(), 0);
        glCreateTextures(GL_TEXTURE_BUFFER, 1, &tex);
        glTextureBuffer(tex, GL_RG32F, buf);
        glBindTextureUnit(3, tex);
        textures.push_back(tex);
        pyramidBuffers.push_back(buf);
    }
    if (r.coneMap) {
        GLuint tex = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &tex);
        glTextureStorage2D(tex, 1, GL_R32F, r.coneMap->width(), r.coneMap->height());
        glTextureSubImage2D(tex, 0, 0, 0, r.coneMap->width(), r.coneMap->height(), GL_RED, GL_FLOAT,
                            r.coneMap->ratios().data());
        glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTextureUnit(4, tex);
        textures.push_back(tex);
    }
    if (r.distanceVolume) {
        const glm::ivec3 n = r.distanceVolume->size();
        GLuint tex = 0;
        glCreateTextures(GL_TEXTURE_3D, 1, &tex);
        glTextureStorage3D(tex, 1, GL_R32F, n.x, n.y, n.z);
        glTextureSubImage3D(tex, 0, 0, 0, 0, n.x, n.y, n.z, GL_RED, GL_FLOAT, r.distanceVolume->distances().data());
        const GLint mode = p.wrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        glTextureParameteri(tex, GL_TEXTURE_WRAP_S, mode);
        glTextureParameteri(tex, GL_TEXTURE_WRAP_T, mode);
        glTextureParameteri(tex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
        glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glBindTextureUnit(5, tex);
        textures.push_back(tex);
    }

    // The mesh: position, normal, uv, dP/du, dP/dv per vertex; a mesh file's too (loadScene put it
    // in p.mesh.fileMesh, which makeMesh draws from, as the renderer does).
    const Mesh mesh = makeMesh(p.mesh);
    GLuint vao = 0, vbo = 0, ibo = 0;
    glCreateVertexArrays(1, &vao);
    glCreateBuffers(1, &vbo);
    glCreateBuffers(1, &ibo);
    glNamedBufferStorage(vbo, GLsizeiptr(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(), 0);
    glNamedBufferStorage(ibo, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(), 0);
    glVertexArrayVertexBuffer(vao, 0, vbo, 0, sizeof(Vertex));
    glVertexArrayElementBuffer(vao, ibo);
    const std::pair<GLint, size_t> attrs[] = {{3, offsetof(Vertex, position)}, {3, offsetof(Vertex, normal)},
                                              {2, offsetof(Vertex, uv)},       {3, offsetof(Vertex, tangent)},
                                              {3, offsetof(Vertex, bitangent)}};
    for (GLuint loc = 0; loc < 5; ++loc) {
        glEnableVertexArrayAttrib(vao, loc);
        glVertexArrayAttribFormat(vao, loc, attrs[loc].first, GL_FLOAT, GL_FALSE, GLuint(attrs[loc].second));
        glVertexArrayAttribBinding(vao, loc, 0);
    }

    // An RGBA8 colour target and a depth buffer; the fragment's other outputs go nowhere.
    const glm::ivec2 size = p.renderSize;
    GLuint color = 0, depth = 0, fbo = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &color);
    glTextureStorage2D(color, 1, colorFormat, size.x, size.y);
    glCreateTextures(GL_TEXTURE_2D, 1, &depth);
    glTextureStorage2D(depth, 1, GL_DEPTH_COMPONENT32F, size.x, size.y);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, color, 0);
    glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, depth, 0);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0};
    glNamedFramebufferDrawBuffers(fbo, 1, buffers);
    EXPECT_EQ(glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));

    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, size.x, size.y);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    const glm::vec4 bg(p.background, 1.0f);
    glClearNamedFramebufferfv(fbo, GL_COLOR, 0, glm::value_ptr(bg));
    const float one = 1.0f;
    glClearNamedFramebufferfv(fbo, GL_DEPTH, 0, &one);
    glUseProgram(prog);
    // The vertex stage is the harness's own; every fragment uniform keeps its exported default.
    const CameraFrame cam = cameraFrame(p.camera, float(size.x) / float(size.y));
    glUniformMatrix4fv(glGetUniformLocation(prog, "uHarnessViewProjection"), 1, GL_FALSE,
                       glm::value_ptr(cam.viewProjection));
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);

    Image rgb(size.x, size.y, 3);
    std::vector<float> rows(size_t(size.x) * size_t(size.y) * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, size.x, size.y, GL_RGB, GL_FLOAT, rows.data());
    const size_t stride = size_t(size.x) * 3;
    for (int y = 0; y < size.y; ++y)
        std::copy_n(rows.begin() + ptrdiff_t(size_t(size.y - 1 - y) * stride), stride,
                    rgb.pixels.begin() + ptrdiff_t(size_t(y) * stride));
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));

    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &color);
    glDeleteTextures(1, &depth);
    glDeleteTextures(GLsizei(textures.size()), textures.data());
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ibo);
    if (!pyramidBuffers.empty()) glDeleteBuffers(GLsizei(pyramidBuffers.size()), pyramidBuffers.data());
    for (GLuint unit : {3u, 6u}) glBindTextureUnit(unit, 0);
    glDeleteVertexArrays(1, &vao);
    glDeleteProgram(prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    return rgb;
}

Image rgbOf(const Image& rgba) {
    Image rgb(rgba.width, rgba.height, 3);
    for (size_t i = 0; i < size_t(rgba.width) * size_t(rgba.height); ++i)
        for (int c = 0; c < 3; ++c) rgb.pixels[i * 3 + size_t(c)] = rgba.pixels[i * 4 + size_t(c)];
    return rgb;
}

class ExportHarness : public ::testing::TestWithParam<fs::path> {};

TEST_P(ExportHarness, DrawsRendersPicture) {
    LoadedScene scene = loadScene(GetParam().string());
    scene.preset.renderSize = kHarnessSize;  // before export: the camera defaults use its aspect
    const std::string fragment = exportOf(scene, GetParam().string());

    Renderer& renderer = glRenderer();
    renderer.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
    renderer.render();
    const Image expected = rgbOf(renderer.readback(false).color);
    const Image actual = harnessRender(scene, fragment);

    const ImageComparison c = compareImages(actual, expected, kSameRendererMaxError);
    EXPECT_FALSE(c.sizeMismatch);
    EXPECT_LE(c.maxError, kSameRendererMaxError) << "mean " << c.meanError << ", " << c.failCount << " pixels off";
    if (HasFailure()) {
        const fs::path dir = scratchDir("export", GetParam().stem().string());
        writePng8(actual, (dir / "harness.png").string());
        writePng8(expected, (dir / "render.png").string());
        writePng8(diffImage(actual, expected), (dir / "diff.png").string());
        std::ofstream(dir / "exported.frag") << fragment;
        ADD_FAILURE() << "pictures under " << dir;
    }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ExportHarness, ::testing::ValuesIn(shippedPresets()),
                         [](const ::testing::TestParamInfo<fs::path>& param) {
                             std::string name = param.param.stem().string();
                             for (char& ch : name)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return name;
                         });

// ------------------------------------------------------------------------------------------------
// plab export --function: the GLSL chunk inside a host shader of the caller's own
// ------------------------------------------------------------------------------------------------

// What a caller writes around the chunk: its own #version, textures, varyings and output; E from
// its own frame through the chunk's plabToTextureSpace, the footprint from its own derivatives, its
// textures passed as the function's first parameters. The camera is the preset's at the harness
// size, written in as literals (the chunk has no uniforms).
// The sampler parameters the header's signature lists ("sampler2D uHeightMap, samplerBuffer
// uMaxPyramid, vec2 To, ..."): (type, name) pairs, in order.
std::vector<std::pair<std::string, std::string>> samplerParams(const std::string& chunk) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(chunk, m, std::regex(R"(//   \w+ plabShiftedUv\(([^)]*)\))")));
    std::vector<std::pair<std::string, std::string>> out;
    static const std::regex param(R"((\w*sampler\w+)\s+(\w+))");
    const std::string list = m[1].str();
    for (std::sregex_iterator it(list.begin(), list.end(), param), end; it != end; ++it)
        out.emplace_back((*it)[1].str(), (*it)[2].str());
    return out;
}

std::string functionHost(const LoadedScene& scene, const std::string& chunk, bool depth) {
    const Preset& p = scene.preset;
    // The caller's own textures, at the units the harness binds, passed to the function.
    const std::map<std::string, int> units{{"uHeightMap", 0}, {"uMaxPyramid", 3}, {"uConeMap", 4}, {"uDistanceMap", 5}};
    std::string declarations, args;
    for (const auto& [type, name] : samplerParams(chunk)) {
        EXPECT_TRUE(units.count(name)) << name;
        declarations += "layout(binding = " + std::to_string(units.count(name) ? units.at(name) : 0) + ") uniform " + type +
                        " host" + name + ";\n";
        args += "host" + name + ", ";
    }
    const CameraFrame cam = cameraFrame(p.camera, float(p.renderSize.x) / float(p.renderSize.y));
    const bool ortho = p.camera.projection == Projection::Orthographic;
    const glm::vec3 v = ortho ? -cam.forward : cam.eye;
    const std::string eye = "vec3(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
    std::string host = "#version 450 core\n" + chunk + "\n" + declarations +
                       "in vec3 vWorldPos;\nin vec3 vNormal;\nin vec2 vUv;\nin vec3 vDpdu;\nin vec3 vDpdv;\n"
                       "layout(location = 0) out vec4 oHost;\nvoid main() {\n"
                       "    vec4 footprint = vec4(dFdx(vUv), dFdy(vUv));\n";
    host += ortho ? "    vec3 toEye = " + eye + ";\n" : "    vec3 toEye = normalize(" + eye + " - vWorldPos);\n";
    host += "    vec3 E = plabToTextureSpace(vDpdu, vDpdv, vNormal, toEye);\n";
    host += depth ? "    float hitHeight = -1.0;\n    oHost = vec4(plabShiftedUv(" + args + "vUv, E, footprint, hitHeight), hitHeight, 1.0);\n"
                  : "    oHost = vec4(plabShiftedUv(" + args + "vUv, E, footprint), 0.0, 1.0);\n";
    return host + "}\n";
}

// Every shipped preset but the lod_fade ones (that effect mixes the renderer's uv back toward To:
// the caller's material, not the function): the chunk, called from the host, gives the renderer's
// technique uv within 1e-5 uv at all but 0.1% of the pixels the renderer covers (the same technique
// source in another program, fed by the host's own vertex stage: where E differs in its last bits a
// relief edge can fall one layer over; relief_pyramids_sphere has 6 such pixels of 8096, the other
// presets none), and with depth_offset the hit's height s (h(uv) - r) at that uv (core bilinear
// sampling, within 1e-4 uv units).
TEST(ExportFunction, GlslChunkGivesTheRenderersUvOnEveryShippedPreset) {
    constexpr double kUvTolerance = 1e-5;
    int presets = 0;
    for (const fs::path& path : shippedPresets()) {
        LoadedScene scene = loadScene(path.string());
        const ShaderVariant variant = variantForPreset(scene.preset);
        if (variant.has(Effect::LodFade)) continue;
        SCOPED_TRACE(path.string());
        scene.preset.renderSize = kHarnessSize;
        ExportInput input = exportInputFor(scene.preset, scene.heightMap, path.string());
        input.function = true;
        const std::string chunk = exportFragmentShader(shaderRoot(), input);
        EXPECT_FALSE(std::regex_search(chunk, std::regex(R"((^|\n)\s*#\s*version)"))) << "a chunk has no #version of its own";
        EXPECT_EQ(chunk.find("plabHost"), std::string::npos);
        EXPECT_FALSE(std::regex_search(chunk, std::regex(R"((^|\n)\s*(layout\([^)]*\)\s*)?uniform\s+\w*sampler)")))
            << "the textures are the function's parameters, not file-scope samplers";
        if (scene.preset.technique.sanitized().kind != TechniqueKind::Flat || variant.has(Effect::DepthOffset)) {
            EXPECT_FALSE(samplerParams(chunk).empty());
        }
        const bool depth = variant.has(Effect::DepthOffset);
        Renderer& renderer = glRenderer();  // and the context the harness draws in
        renderer.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
        renderer.render();
        const RenderTargets t = renderer.readback(true);
        const Image actual = harnessRender(scene, functionHost(scene, chunk, depth), GL_RGBA32F);
        ASSERT_EQ(actual.width, t.uvTo.width);
        int covered = 0, off = 0;
        double worst = 0.0, worstHeight = 0.0;
        for (int y = 0; y < actual.height; ++y)
            for (int x = 0; x < actual.width; ++x) {
                if (!t.covered(x, y)) continue;
                ++covered;
                const double du = std::abs(actual.at(x, y, 0) - t.uvTo.at(x, y, 0));
                const double dv = std::abs(actual.at(x, y, 1) - t.uvTo.at(x, y, 1));
                worst = std::max({worst, du, dv});
                if (du > kUvTolerance || dv > kUvTolerance) ++off;
                if (depth) {
                    const double u = actual.at(x, y, 0), v = actual.at(x, y, 1);
                    const double z = scene.preset.technique.heightScale *
                                     (scene.heightMap.sample(u, v, scene.preset.wrap) - scene.preset.technique.referencePlane);
                    worstHeight = std::max(worstHeight, std::abs(actual.at(x, y, 2) - z));
                }
            }
        EXPECT_GT(covered, 1000);
        EXPECT_LE(off, covered / 1000) << "of " << covered << " pixels; worst " << worst;
        EXPECT_LE(worstHeight, 1e-4);
        ++presets;
    }
    EXPECT_GE(presets, 18);
}

}  // namespace
}  // namespace plab::test
