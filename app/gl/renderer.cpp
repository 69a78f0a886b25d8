// [SECTION] helpers: textures, readback     [SECTION] scene upload (+ cone/distance/maxmip structures)
// [SECTION] frame
#include "gl/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/camera.h"
#include "core/generators.h"

namespace plab {

// [SECTION] helpers ------------------------------------------------------------------------------
namespace {

void checkGl(const char* where) {
    if (GLenum err = glGetError(); err != GL_NO_ERROR)
        throw std::runtime_error(fmt::format("GL error 0x{:x} in {}", unsigned(err), where));
}

GLuint makeTexture(const Image& image, GLenum internalFormat, Wrap wrap, bool mipmaps) {
    static const GLenum formats[] = {0, GL_RED, GL_RG, GL_RGB, GL_RGBA};
    GLuint tex = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    const GLsizei levels =
        mipmaps ? GLsizei(std::floor(std::log2(std::max(image.width, image.height)))) + 1 : 1;
    glTextureStorage2D(tex, levels, internalFormat, image.width, image.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Image rows are top-first and so is texel row j = v * H: upload as is, v = 0 at row 0.
    glTextureSubImage2D(tex, 0, 0, 0, image.width, image.height, formats[image.channels], GL_FLOAT,
                        image.pixels.data());
    const GLint wrapMode = wrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTextureParameteri(tex, GL_TEXTURE_WRAP_S, wrapMode);
    glTextureParameteri(tex, GL_TEXTURE_WRAP_T, wrapMode);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    if (mipmaps) glGenerateTextureMipmap(tex);
    checkGl("texture upload");
    return tex;
}

// Image rows [rowBegin, rowEnd) of the attachment (all of them by default), top first.
Image readTexture(GLuint fbo, GLenum attachment, glm::ivec2 size, GLenum format, int channels, int rowBegin = 0,
                  int rowEnd = -1) {
    if (rowEnd < 0) rowEnd = size.y;
    const int height = rowEnd - rowBegin;
    Image image(size.x, height, channels);
    std::vector<float> rows(image.pixels.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    if (attachment != GL_DEPTH_ATTACHMENT) glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // GL's row 0 is the bottom one; images are top-first.
    glReadPixels(0, size.y - rowEnd, size.x, height, format, GL_FLOAT, rows.data());
    checkGl("readback");
    const size_t stride = size_t(size.x) * channels;
    for (int y = 0; y < height; ++y)
        std::copy_n(rows.begin() + ptrdiff_t(size_t(height - 1 - y) * stride), stride,
                    image.pixels.begin() + ptrdiff_t(size_t(y) * stride));
    return image;
}

void deleteTexture(GLuint& tex) {
    if (tex) glDeleteTextures(1, &tex);
    tex = 0;
}

}  // namespace

Renderer::Renderer(std::string shaderDir) : mShaderDir(std::move(shaderDir)) {}

Renderer::~Renderer() {
    releaseScene();
    deleteTexture(mColorTex);
    deleteTexture(mUvToTex);
    deleteTexture(mEyeStepsTex);
    deleteTexture(mCostTex);
    deleteTexture(mFootprintTex);
    deleteTexture(mDepthTex);
    if (mFbo) glDeleteFramebuffers(1, &mFbo);
    if (mParamsUbo) glDeleteBuffers(1, &mParamsUbo);
}

std::string Renderer::rendererName() const {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "unknown";
}

ProgramBuild Renderer::buildVariant(const ShaderVariant& variant) {
    const ExpandedSource vs = expandShader(mShaderDir, "parallax.vert", variant.defines());
    const ExpandedSource fs = expandShader(mShaderDir, "parallax.frag", variant.defines());
    mShaderFiles = vs.paths;
    mVertexFiles = vs.paths;
    mVertexFiles.erase(std::remove(mVertexFiles.begin(), mVertexFiles.end(), std::string()), mVertexFiles.end());
    for (const auto& path : fs.paths)
        if (!path.empty() && std::find(mShaderFiles.begin(), mShaderFiles.end(), path) == mShaderFiles.end())
            mShaderFiles.push_back(path);
    mShaderFiles.erase(std::remove(mShaderFiles.begin(), mShaderFiles.end(), std::string()), mShaderFiles.end());
    return ProgramBuild::build(vs, fs);
}

Renderer::Reload Renderer::rebuildProgram() {
    Reload reload;
    try {
        ProgramBuild build = buildVariant(mVariant);
        reload.messages = std::move(build.messages);
        reload.ok = build.program.valid();
        if (reload.ok) {
            mReplaced.reset();
            mCandidate.reset();
            mPrograms.clear();
            mProgramUse.clear();
            mProgram = &mPrograms.emplace(mVariant.key(), std::move(build.program)).first->second;
            mProgramUse[mVariant.key()] = ++mProgramClock;
        }
    } catch (const ShaderSourceError& e) {
        reload.messages.push_back({"", 0, "error", e.what()});
    }
    return reload;
}

Renderer::Reload Renderer::buildCandidate(bool warm) {
    Reload reload;
    mCandidate.reset();
    try {
        ProgramBuild build = buildVariant(mVariant);
        reload.messages = std::move(build.messages);
        reload.ok = build.program.valid();
        if (!reload.ok) return reload;
        mCandidate = std::move(build.program);
        mCandidateKey = mVariant.key();
        if (warm) reload.codegenMs = warmCandidate();
    } catch (const ShaderSourceError& e) {
        reload.messages.push_back({"", 0, "error", e.what()});
    }
    return reload;
}

double Renderer::warmCandidate() {
    if (!mCandidate) return 0.0;
    const Program* good = mProgram;
    mProgram = &*mCandidate;  // warmUp draws it, with no fragment run
    const auto start = std::chrono::steady_clock::now();
    try {
        warmUp();
    } catch (...) {
        mProgram = good;
        throw;
    }
    mProgram = good;
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool Renderer::adoptCandidate() {
    if (!mCandidate) return false;
    if (mCandidateKey != mVariant.key()) {
        mCandidate.reset();
        return false;
    }
    mReplaced.reset();
    for (auto& [key, program] : mPrograms)
        if (&program == mProgram) {
            mReplaced = std::move(program);
            mReplacedKey = key;
        }
    mPrograms.clear();  // every other variant is rebuilt from the new sources on use
    mProgramUse.clear();
    mProgram = &mPrograms.emplace(mCandidateKey, std::move(*mCandidate)).first->second;
    mProgramUse[mCandidateKey] = ++mProgramClock;
    mCandidate.reset();
    return true;
}

bool Renderer::revertProgram() {
    if (!mReplaced || mReplacedKey != mVariant.key()) return false;
    mPrograms.clear();
    mProgramUse.clear();
    mProgram = &mPrograms.emplace(mReplacedKey, std::move(*mReplaced)).first->second;
    mProgramUse[mReplacedKey] = ++mProgramClock;
    mReplaced.reset();
    return true;
}

const Program& Renderer::programFor(const ShaderVariant& variant) {
    if (auto it = mPrograms.find(variant.key()); it != mPrograms.end()) {
        mProgramUse[variant.key()] = ++mProgramClock;
        return it->second;
    }
    ProgramBuild build = buildVariant(variant);
    if (!build.program.valid()) {
        // The text first: an argument list may move the messages out before it formats them.
        std::string what = fmt::format("shader variant {:#x} does not build:\n{}", variant.key(), build.log());
        throw ShaderBuildError(what, std::move(build.messages));
    }
    const Program& built = mPrograms.emplace(variant.key(), std::move(build.program)).first->second;
    mProgramUse[variant.key()] = ++mProgramClock;
    // Keep the kProgramCacheEntries most recently used programs (each costs llvmpipe a few MB of
    // generated code), never the one drawing now nor the one just built.
    while (mPrograms.size() > kProgramCacheEntries) {
        uint32_t oldest = variant.key();
        uint64_t oldestUse = UINT64_MAX;
        for (const auto& [key, program] : mPrograms)
            if (key != variant.key() && &program != mProgram && mProgramUse[key] < oldestUse)
                oldest = key, oldestUse = mProgramUse[key];
        if (oldest == variant.key()) break;
        mPrograms.erase(oldest);
        mProgramUse.erase(oldest);
    }
    return built;
}

// [SECTION] scene upload -------------------------------------------------------------------------
void Renderer::releaseScene() {
    deleteTexture(mPyramidTex);
    if (mPyramidBuf) glDeleteBuffers(1, &mPyramidBuf);
    mPyramidBuf = 0;
    deleteTexture(mConeTex);
    deleteTexture(mDistanceTex);
    mResources = {};
    deleteTexture(mHeightTex);
    deleteTexture(mHeightMipsTex);
    deleteTexture(mAlbedoTex);
    deleteTexture(mGradientTex);
    deleteTexture(mNormalTex);
    if (mVao) glDeleteVertexArrays(1, &mVao);
    if (mVbo) glDeleteBuffers(1, &mVbo);
    if (mIbo) glDeleteBuffers(1, &mIbo);
    mVao = mVbo = mIbo = 0;
}

void Renderer::setScene(const Preset& preset, const HeightMap& heightMap, const Image& albedo,
                        const Image& normalMap) {
    if (preset.normalMap && (normalMap.pixels.empty() || normalMap.channels != 3))
        throw std::invalid_argument("Renderer::setScene: the preset names a normal map but no decoded one was given");
    releaseScene();
    Image height(heightMap.width(), heightMap.height(), 1);
    height.pixels = heightMap.texels();
    mHeightTex = makeTexture(height, GL_R32F, preset.wrap, false);
    mAlbedoTex = makeTexture(albedo, GL_RGB32F, preset.wrap, true);
    mGradientTex = makeTexture(heightGradient(heightMap, preset.wrap), GL_RG32F, preset.wrap, false);
    // Level 0 only, like the height map: lighting reads it at the technique's uv with textureLod 0.
    if (preset.normalMap) mNormalTex = makeTexture(normalMap, GL_RGB32F, preset.wrap, false);
    mHeightMap = heightMap;
    mWrap = preset.wrap;
    if (!mParamsUbo) {
        glCreateBuffers(1, &mParamsUbo);
        glNamedBufferStorage(mParamsUbo, sizeof(TechniqueParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
    }

    const Mesh mesh = makeMesh(preset.mesh);
    glCreateVertexArrays(1, &mVao);
    glCreateBuffers(1, &mVbo);
    glCreateBuffers(1, &mIbo);
    glNamedBufferStorage(mVbo, GLsizeiptr(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(), 0);
    glNamedBufferStorage(mIbo, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(), 0);
    glVertexArrayVertexBuffer(mVao, 0, mVbo, 0, sizeof(Vertex));
    glVertexArrayElementBuffer(mVao, mIbo);
    struct Attr { GLuint loc; GLint n; size_t offset; };
    const Attr attrs[] = {{0, 3, offsetof(Vertex, position)}, {1, 3, offsetof(Vertex, normal)},
                          {2, 2, offsetof(Vertex, uv)},       {3, 4, offsetof(Vertex, tangent)},
                          {4, 3, offsetof(Vertex, bitangent)}};
    for (const Attr& a : attrs) {
        glEnableVertexArrayAttrib(mVao, a.loc);
        glVertexArrayAttribFormat(mVao, a.loc, a.n, GL_FLOAT, GL_FALSE, GLuint(a.offset));
        glVertexArrayAttribBinding(mVao, a.loc, 0);
    }
    mIndexCount = GLsizei(mesh.indices.size());
    checkGl("mesh upload");
    setView(preset);
}

// Uploads what `technique` reads and is not up yet: the max pyramid as one RG32F buffer texture
// (each node's max and min; a 2D texture for the structures-2D variant, setStructures2D),
// every level row-major one after another, with a uniform block of each level's first texel and
// width (common/structures.glsl: a fetch at a fixed level 0 costs llvmpipe about half of a 2D
// texelFetch whose mip level varies lane by lane, measured side by side), the cone map as
// an R32F texture (texelFetch'd), the distance volume as an R32F 3D texture (trilinear, u and v
// wrapped like the map, w clamped). Structures come from the core's caches (built once per map).
void Renderer::uploadResources(const TechniqueSettings& technique) {
    const TechniqueSettings t = technique.sanitized();
    if (mHeightMap.empty()) return;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // filter_reads: the height map again with its box-filtered mip chain (core/heightmap.h), read
    // by textureLod at the footprint's LOD (unit 8; only the filtered-reads variant samples it).
    if (readsFilteredHeights(t) && !mHeightMipsTex) {
        mResources.heightMips = cachedHeightMips(mHeightMap);
        const std::vector<HeightMap>& chain = *mResources.heightMips;
        glCreateTextures(GL_TEXTURE_2D, 1, &mHeightMipsTex);
        glTextureStorage2D(mHeightMipsTex, GLsizei(chain.size() + 1), GL_R32F, mHeightMap.width(), mHeightMap.height());
        glTextureSubImage2D(mHeightMipsTex, 0, 0, 0, mHeightMap.width(), mHeightMap.height(), GL_RED, GL_FLOAT,
                            mHeightMap.texels().data());
        for (size_t k = 0; k < chain.size(); ++k)
            glTextureSubImage2D(mHeightMipsTex, GLint(k + 1), 0, 0, chain[k].width(), chain[k].height(), GL_RED,
                                GL_FLOAT, chain[k].texels().data());
        const GLint wrapMode = mWrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        glTextureParameteri(mHeightMipsTex, GL_TEXTURE_WRAP_S, wrapMode);
        glTextureParameteri(mHeightMipsTex, GL_TEXTURE_WRAP_T, wrapMode);
        glTextureParameteri(mHeightMipsTex, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(mHeightMipsTex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        checkGl("height mip chain upload");
    }
    if (!needsResources(t.kind)) return;
    if (t.kind == TechniqueKind::Maxmip && mPyramidTex && mPyramid2D != mStructures2D) {
        deleteTexture(mPyramidTex);  // uploaded for the other variant
        if (mPyramidBuf) glDeleteBuffers(1, &mPyramidBuf);
        mPyramidBuf = 0;
    }
    if (t.kind == TechniqueKind::Maxmip && !mPyramidTex) {
        mResources.pyramid = cachedMaxPyramid(mHeightMap, mWrap);
        const MaxPyramid& p = *mResources.pyramid;
        std::vector<float> texels = flatMaxMinTexels(p);  // (max, min) per node
        const int64_t count = int64_t(texels.size() / 2);
        mPyramid2D = mStructures2D;
        if (mStructures2D) {
            // The same flat array, kPyramidRowTexels a row (shaders/common/structures.glsl), the last
            // row padded; texelFetch'd.
            const int width = int(std::min<int64_t>(count, kPyramidRowTexels));
            const int rows = int((count + kPyramidRowTexels - 1) / kPyramidRowTexels);
            GLint maxSize = 0;
            glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
            if (rows > maxSize)
                throw std::runtime_error(fmt::format("max pyramid of {} cells: {} rows of {} exceed the GL's 2D textures ({})",
                                                     count, rows, kPyramidRowTexels, maxSize));
            texels.resize(size_t(width) * size_t(rows) * 2, 0.0f);
            glCreateTextures(GL_TEXTURE_2D, 1, &mPyramidTex);
            glTextureStorage2D(mPyramidTex, 1, GL_RG32F, width, rows);
            glTextureSubImage2D(mPyramidTex, 0, 0, 0, width, rows, GL_RG, GL_FLOAT, texels.data());
            glTextureParameteri(mPyramidTex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTextureParameteri(mPyramidTex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        } else {
            GLint maxTexels = 0;
            glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
            if (count > int64_t(maxTexels))
                throw std::runtime_error(
                    fmt::format("max pyramid of {} cells: the GL's texture buffers hold {}", count, maxTexels));
            glCreateBuffers(1, &mPyramidBuf);
            glNamedBufferStorage(mPyramidBuf, GLsizeiptr(texels.size() * sizeof(float)), texels.data(), 0);
            glCreateTextures(GL_TEXTURE_BUFFER, 1, &mPyramidTex);
            glTextureBuffer(mPyramidTex, GL_RG32F, mPyramidBuf);
        }
        checkGl("max pyramid upload");
    }
    if (t.kind == TechniqueKind::Cone && !mConeTex) {
        mResources.coneMap = cachedConeMap(mHeightMap, mWrap);
        const ConeMap& c = *mResources.coneMap;
        glCreateTextures(GL_TEXTURE_2D, 1, &mConeTex);
        glTextureStorage2D(mConeTex, 1, GL_R32F, c.width(), c.height());
        glTextureSubImage2D(mConeTex, 0, 0, 0, c.width(), c.height(), GL_RED, GL_FLOAT, c.ratios().data());
        glTextureParameteri(mConeTex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(mConeTex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        checkGl("cone map upload");
    }
    if (t.kind == TechniqueKind::Distance && !mDistanceTex && t.heightScale > 0.0f) {
        mResources.distanceVolume = cachedDistanceVolume(mHeightMap, mWrap, t.distanceLayers, t.heightScale);
        const DistanceVolume& v = *mResources.distanceVolume;
        const glm::ivec3 n = v.size();
        glCreateTextures(GL_TEXTURE_3D, 1, &mDistanceTex);
        glTextureStorage3D(mDistanceTex, 1, GL_R32F, n.x, n.y, n.z);
        glTextureSubImage3D(mDistanceTex, 0, 0, 0, 0, n.x, n.y, n.z, GL_RED, GL_FLOAT, v.distances().data());
        const GLint wrapMode = mWrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        glTextureParameteri(mDistanceTex, GL_TEXTURE_WRAP_S, wrapMode);
        glTextureParameteri(mDistanceTex, GL_TEXTURE_WRAP_T, wrapMode);
        glTextureParameteri(mDistanceTex, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
        glTextureParameteri(mDistanceTex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(mDistanceTex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        checkGl("distance volume upload");
    }
}

void Renderer::setView(const Preset& preset) {
    if (preset.normalMap.has_value() != (mNormalTex != 0))
        throw std::invalid_argument("Renderer::setView: a normal map added or removed needs setScene");
    uploadResources(preset.technique);
    mPreset = preset;
    mEffects = mEffectOverride ? *mEffectOverride : selectEffects(preset);
    mVariant = variantFor(preset.technique, mEffects);
    mVariant.structures2D = mStructures2D;
    mVariant.pow2Repeat = mPow2Walk && pow2RepeatWalk(mPreset.technique.kind, mWrap, mHeightMap.width(), mHeightMap.height());
    mProgram = &programFor(mVariant);
}

// The targets are allocated at the largest size drawn so far and a smaller frame uses their
// lower-left corner (viewport, scissored clears, readback of that corner): the editor's governor
// changes the size from frame to frame, and reallocating five targets each time (about 60 MB at
// 1280x720) showed as frame-time spikes.
void Renderer::ensureFramebuffer(glm::ivec2 size) {
    if (mFbo && size.x <= mFbCapacity.x && size.y <= mFbCapacity.y) {
        mFbSize = size;
        return;
    }
    const glm::ivec2 frame = size;
    size = glm::max(size, mFbCapacity);
    deleteTexture(mColorTex);
    deleteTexture(mUvToTex);
    deleteTexture(mEyeStepsTex);
    deleteTexture(mCostTex);
    deleteTexture(mFootprintTex);
    deleteTexture(mDepthTex);
    if (mFbo) glDeleteFramebuffers(1, &mFbo);
    auto target = [&](GLenum format) {
        GLuint tex = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &tex);
        glTextureStorage2D(tex, 1, format, size.x, size.y);
        return tex;
    };
    mColorTex = target(GL_RGBA8);
    mUvToTex = target(GL_RGBA32F);
    mEyeStepsTex = target(GL_RGBA32F);
    mCostTex = target(GL_RGBA32F);
    mFootprintTex = target(GL_RGBA32F);
    mDepthTex = target(GL_DEPTH_COMPONENT32F);
    glCreateFramebuffers(1, &mFbo);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT0, mColorTex, 0);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT1, mUvToTex, 0);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT2, mEyeStepsTex, 0);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT3, mCostTex, 0);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT4, mFootprintTex, 0);
    glNamedFramebufferTexture(mFbo, GL_DEPTH_ATTACHMENT, mDepthTex, 0);
    applyDrawBuffers();
    if (glCheckNamedFramebufferStatus(mFbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("offscreen framebuffer incomplete");
    mFbCapacity = size;
    mFbSize = frame;
    checkGl("framebuffer");
}

// [SECTION] frame --------------------------------------------------------------------------------
// The technique's parameter block and textures (height map, structures), shared by the mesh
// program and the case-evaluation program: the block is core's techniqueParams, the very struct the
// CPU twin runs with, uploaded as it is into the uniform buffer at kTechniqueParamsBinding.
void Renderer::applyTechnique() const {
    TechniqueResources uploaded;  // only what is on the GPU: a structure not uploaded reads as none
    if (mHeightMipsTex) uploaded.heightMips = mResources.heightMips;
    if (mPyramidTex) uploaded.pyramid = mResources.pyramid;
    if (mConeTex) uploaded.coneMap = mResources.coneMap;
    if (mDistanceTex) uploaded.distanceVolume = mResources.distanceVolume;
    const TechniqueParams params = techniqueParams(mPreset.technique, mHeightMap, mWrap, uploaded);
    glNamedBufferSubData(mParamsUbo, 0, sizeof params, &params);
    glBindBufferBase(GL_UNIFORM_BUFFER, GLuint(kTechniqueParamsBinding), mParamsUbo);
    glBindTextureUnit(0, mHeightTex);
    glBindTextureUnit(3, mPyramidTex);
    glBindTextureUnit(4, mConeTex);
    glBindTextureUnit(5, mDistanceTex);
}

void Renderer::render(bool finish) {
    drawScene(true);
    if (finish) glFinish();
}

void Renderer::warmUp() {
    drawScene(false);
    glFinish();
}

void Renderer::drawScene(bool fragments) {
    if (!mProgram || !mVao) throw std::logic_error("Renderer::render before setScene");
    const glm::ivec2 size = mPreset.renderSize;
    ensureFramebuffer(size);
    glBindFramebuffer(GL_FRAMEBUFFER, mFbo);
    glViewport(0, 0, size.x, size.y);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glEnable(GL_SCISSOR_TEST);  // clears touch only the frame's corner of the targets
    if (fragments) {
        glScissor(0, 0, size.x, size.y);
        const glm::vec4 bg(mPreset.background, 1.0f);
        const float nan = std::numeric_limits<float>::quiet_NaN();
        const glm::vec4 none(nan);
        glClearNamedFramebufferfv(mFbo, GL_COLOR, 0, glm::value_ptr(bg));
        glClearNamedFramebufferfv(mFbo, GL_COLOR, 1, glm::value_ptr(none));
        glClearNamedFramebufferfv(mFbo, GL_COLOR, 2, glm::value_ptr(none));
        if (mCountCost) {
            glClearNamedFramebufferfv(mFbo, GL_COLOR, 3, glm::value_ptr(none));
            glClearNamedFramebufferfv(mFbo, GL_COLOR, 4, glm::value_ptr(none));
        }
        const float one = 1.0f;
        glClearNamedFramebufferfv(mFbo, GL_DEPTH, 0, &one);
        glDisable(GL_SCISSOR_TEST);
    } else {
        glScissor(0, 0, 0, 0);  // the draw validates (and llvmpipe compiles) but covers no pixel
    }

    const GLuint p = mProgram->id();
    glUseProgram(p);
    const CameraFrame cam = cameraFrame(mPreset.camera, float(size.x) / float(size.y));
    glUniformMatrix4fv(mProgram->uniform("uViewProjection"), 1, GL_FALSE, glm::value_ptr(cam.viewProjection));
    applyTechnique();
    glUniform3fv(mProgram->uniform("uEyePosition"), 1, glm::value_ptr(cam.eye));
    const glm::vec3 toEye = -cam.forward;
    glUniform3fv(mProgram->uniform("uViewToEye"), 1, glm::value_ptr(toEye));
    glUniform1i(mProgram->uniform("uOrthographic"), mPreset.camera.projection == Projection::Orthographic);
    // Effect uniforms (core/effects.h); a variant without the effect has no such uniform and GL
    // ignores location -1.
    glUniform1i(mProgram->uniform("uShadowSteps"), kShadowSteps);
    glUniform1f(mProgram->uniform("uShadowSoftening"), kShadowSoftening);
    glUniform1f(mProgram->uniform("uLodFadeStart"), kLodFadeStartMip);
    const Light light = mPreset.light.value_or(Light{});
    const glm::vec3 lightDir = glm::length(light.direction) > 0.0f ? glm::normalize(light.direction)
                                                                   : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3 lightColor = light.color * light.intensity;
    glUniform3fv(mProgram->uniform("uLightDirection"), 1, glm::value_ptr(lightDir));
    glUniform3fv(mProgram->uniform("uLightColor"), 1, glm::value_ptr(lightColor));
    glUniform1f(mProgram->uniform("uAmbient"), light.ambient);
    glBindTextureUnit(1, mAlbedoTex);
    glBindTextureUnit(2, mGradientTex);
    glBindTextureUnit(6, mNormalTex);  // 0 when the scene has none (the variant then has no sampler)
    glBindTextureUnit(8, mHeightMipsTex);  // 0 unless filter_reads
    glBindVertexArray(mVao);
    glDrawElements(GL_TRIANGLES, mIndexCount, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glDisable(GL_SCISSOR_TEST);
    checkGl("draw");
}

void Renderer::applyDrawBuffers() const {
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                              GLenum(mCountCost ? GL_COLOR_ATTACHMENT3 : GL_NONE),
                              GLenum(mCountCost ? GL_COLOR_ATTACHMENT4 : GL_NONE)};
    glNamedFramebufferDrawBuffers(mFbo, 5, buffers);
}

void Renderer::setCountCost(bool on) {
    mCountCost = on;
    if (mFbo) applyDrawBuffers();
}

RenderTargets Renderer::readback(bool debugTargets) const {
    RenderTargets out;
    out.color = readTexture(mFbo, GL_COLOR_ATTACHMENT0, mFbSize, GL_RGBA, 4);
    if (debugTargets) {
        out.uvTo = readTexture(mFbo, GL_COLOR_ATTACHMENT1, mFbSize, GL_RGBA, 4);
        out.eyeSteps = readTexture(mFbo, GL_COLOR_ATTACHMENT2, mFbSize, GL_RGBA, 4);
        if (mCountCost) {
            out.cost = readTexture(mFbo, GL_COLOR_ATTACHMENT3, mFbSize, GL_RGBA, 4);
            out.footprint = readTexture(mFbo, GL_COLOR_ATTACHMENT4, mFbSize, GL_RGBA, 4);
        }
        out.depth = readTexture(mFbo, GL_DEPTH_ATTACHMENT, mFbSize, GL_DEPTH_COMPONENT, 1);
    }
    return out;
}

RenderTargets Renderer::readbackRayTargets(int rowBegin, int rowEnd) const {
    rowBegin = std::clamp(rowBegin, 0, mFbSize.y);
    rowEnd = std::clamp(rowEnd, rowBegin, mFbSize.y);
    RenderTargets out;
    out.uvTo = readTexture(mFbo, GL_COLOR_ATTACHMENT1, mFbSize, GL_RGBA, 4, rowBegin, rowEnd);
    out.eyeSteps = readTexture(mFbo, GL_COLOR_ATTACHMENT2, mFbSize, GL_RGBA, 4, rowBegin, rowEnd);
    return out;
}

}  // namespace plab
