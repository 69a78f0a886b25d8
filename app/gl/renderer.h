// The renderer: a preset's scene (height map, albedo, mesh, camera, light, technique variant) drawn
// into its own framebuffer (colour + the float debug targets), read back as core images. Needs a
// current GL 4.5 core context (OSMesa or a window); owns every GL object it makes.
#pragma once

#include <cmath>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glad/gl.h>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/mesh.h"
#include "core/preset.h"
#include "core/variant.h"
#include "gl/program.h"

namespace plab {


struct RenderTargets {
    Image color;      // RGBA in [0, 1], sRGB-encoded (what the PNG holds); row 0 = top
    Image uvTo;       // technique uv (x, y), fragment To (z, w); background pixels hold NaN
    Image eyeSteps;   // texture-space E (x, y, z), steps (w); background pixels hold NaN
    Image depth;      // window-space depth (1 channel); 1 = background
    Image cost;       // fetches (x), iterations (y) of the technique; background NaN; only while counted
    Image footprint;  // the technique's footprint input (dFdx(To), dFdy(To)); background NaN; only while counted

    // Whether a surface covers pixel (x, y) (row 0 = top) or pixel index i (row-major): the one
    // test, the technique's uv in attachment 1 is NaN on the background.
    bool covered(int x, int y) const { return !std::isnan(uvTo.at(x, y, 0)); }
    bool covered(size_t i) const { return !std::isnan(uvTo.pixels[i * 4]); }
    // The technique's footprint input at pixel (x, y) (dFdx(To), dFdy(To)); zero where the frame
    // was not counted (no footprint target).
    glm::vec4 techniqueFootprint(int x, int y) const {
        if (footprint.pixels.empty()) return glm::vec4(0.0f);
        return {footprint.at(x, y, 0), footprint.at(x, y, 1), footprint.at(x, y, 2), footprint.at(x, y, 3)};
    }
    long long coveredPixels() const {
        long long n = 0;
        for (size_t i = 0; i < uvTo.pixels.size() / 4; ++i) n += covered(i);
        return n;
    }
};

class Renderer {
public:
    // Compiled variants kept (least recently used dropped first): an editing session that visits
    // every variant stays bounded.
    static constexpr size_t kProgramCacheEntries = 24;

    explicit Renderer(std::string shaderDir);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Uploads the maps and mesh and selects the program variant. Throws std::runtime_error with
    // the compiler messages (file:line) when the variant does not build. `normalMap` is the
    // preset's normal map decoded (core/normal_map.h: 3 channels of unit texture-space normals);
    // it must be given when the preset names one (std::invalid_argument otherwise), else empty.
    void setScene(const Preset& preset, const HeightMap& heightMap, const Image& albedo,
                  const Image& normalMap = Image());
    // Changes only what needs no upload (technique parameters, camera, light, render size); the
    // one exception is a switch to cone, distance or maxmip, whose structure is then uploaded
    // (from the in-memory cache). A new height scale for `distance` keeps the uploaded volume and
    // rescales it conservatively (core/distance_volume.h); setScene builds for the new scale.
    void setView(const Preset& preset);
    // Only the size of the next frames (the editor's reduced-resolution frames while interacting);
    // the camera's aspect follows it.
    void setRenderSize(glm::ivec2 size) { mPreset.renderSize = {std::max(size.x, 1), std::max(size.y, 1)}; }
    glm::ivec2 renderSize() const { return mPreset.renderSize; }

    // Draws one frame into the offscreen framebuffer (preset.renderSize). Returns after glFinish
    // when `finish`, for timing.
    void render(bool finish = false);
    // The frame's draw with an empty scissor box, then glFinish: the driver validates the state and
    // builds the program's code for it (llvmpipe generates its fragment code at the first draw),
    // but no fragment runs, so even a shader loop that never ends returns. What `plab render` and
    // `replay` do before their --time-limit is armed, so the limit is the frame's, not the
    // compiler's. Leaves the targets as they were.
    void warmUp();
    RenderTargets readback(bool debugTargets = true) const;
    // Only uvTo and eyeSteps, and only the image rows [rowBegin, rowEnd) (row 0 = top; the images
    // are that many rows high): what the editor's error heat map reads, a band a frame, because a
    // whole float target takes ~0.1 s to read back on llvmpipe at 1280x720.
    RenderTargets readbackRayTargets(int rowBegin, int rowEnd) const;
    // Whether frames also write each pixel's technique cost (fetches, iterations) into a fourth
    // target that readback returns as `cost` (off by default: the bench turns it on for its
    // readback frame, so timed frames do not pay for the extra float target).
    void setCountCost(bool on);

    // Hot reload: rebuilds the current variant from disk. On success the new program replaces the
    // old one (and every other cached variant is dropped, to be rebuilt on use); on failure the
    // last good program keeps drawing. Returns the build with its file:line messages.
    struct Reload {
        bool ok = false;
        std::vector<CompileMessage> messages;
        double codegenMs = 0.0;  // buildCandidate: of its time, the code generation (warmUp's draw)
    };
    Reload rebuildProgram();
    // Hot reload with a trial (the editor, platform/warm_trial.h): the current variant rebuilt from
    // disk into a candidate that does not draw yet (the last good program keeps drawing) and whose
    // code is generated by warmUp's empty draw, so adopting it costs no compile. adoptCandidate()
    // makes it the program, keeping the one it replaces for revertProgram() (the trial refused a
    // frame the candidate had not been tried on yet); false when there is none or the variant has
    // changed since it was built (the caller rebuilds). dropCandidate() forgets it.
    // `warm` false: built only; warmCandidate() generates its code later (returns its ms).
    Reload buildCandidate(bool warm = true);
    double warmCandidate();
    // The files the current variant's vertex stage was built from (a subset of shaderFiles()).
    const std::vector<std::string>& vertexShaderFiles() const { return mVertexFiles; }
    bool hasCandidate() const { return mCandidate.has_value(); }
    bool adoptCandidate();
    void dropCandidate() { mCandidate.reset(); }
    // The program adoptCandidate replaced draws again (when the variant is still its own); true
    // when it did.
    bool revertProgram();
    // Every shader file the current variant was built from (absolute paths), for file watching.
    const std::vector<std::string>& shaderFiles() const { return mShaderFiles; }

    GLuint framebuffer() const { return mFbo; }  // colour attachment 0 is the picture
    // The last frame's size. The targets may be larger (allocated for the largest frame so far):
    // the frame is their lower-left corner, which is what readback returns.
    glm::ivec2 framebufferSize() const { return mFbSize; }

    // Runs the current scene's technique (preset.technique, its map, wrap and structures) on
    // arbitrary fragments, one per case, through shaders/tests/grid.frag: the same shared source and
    // uniforms as the mesh program, with To and E given instead of rasterised. For the stability
    // grid and the probe-vs-GPU checks. Needs setScene first.
    struct CaseResult {
        glm::vec2 uv{0.0f};
        int steps = 0;
        int fetches = 0;  // every texture read the technique made
    };
    // `footprints`: each case's footprint input (dFdx(To), dFdy(To)); empty: none (zero) for every case.
    std::vector<CaseResult> evaluateCases(const std::vector<glm::vec2>& To, const std::vector<glm::vec3>& eyeTS,
                                          const std::vector<glm::vec4>& footprints = {});

    std::string rendererName() const;  // GL_RENDERER
    const ShaderVariant& variant() const { return mVariant; }
    // The current scene's effect selection (kept, dropped with reasons), and its linked program
    // (for tests that inspect the active uniforms).
    const EffectSelection& effects() const { return mEffects; }
    // Tests: the next setScene / setView uses exactly this selection instead of the preset's
    // filtered one (selectEffects), e.g. a dropped effect forced back into the variant to see
    // what it would have drawn; nullopt restores the filter.
    void setEffectOverride(std::optional<EffectSelection> selection) { mEffectOverride = std::move(selection); }
    // The next setScene / setView draws the PLAB_STRUCTURES_2D variant (core/variant.h bit 18: what
    // plab export gives GLSL ES): the max pyramid uploaded as an RG32F 2D texture
    // kPyramidRowTexels wide instead of a buffer texture, the patch corners read by texelFetch.
    // Off by default; tests check that it draws what the default variant draws.
    void setStructures2D(bool on) { mStructures2D = on; }
    // The next setScene / setView may draw maxmip's power-of-two walk where the map allows it
    // (PLAB_POW2_REPEAT, core/variant.h bit 20; on by default). Off, every map takes the general
    // walk: tests check that the two draw the same.
    void setPow2Walk(bool allowed) { mPow2Walk = allowed; }
    glm::ivec2 heightMapSize() const { return {mHeightMap.width(), mHeightMap.height()}; }  // the scene's
    GLuint programId() const { return mProgram ? mProgram->id() : 0; }
    size_t cachedProgramCount() const { return mPrograms.size(); }
    const std::string& shaderDir() const { return mShaderDir; }

private:
    const Program& programFor(const ShaderVariant& variant);
    ProgramBuild buildVariant(const ShaderVariant& variant);
    void ensureFramebuffer(glm::ivec2 size);
    void releaseScene();
    void uploadResources(const TechniqueSettings& technique);
    void applyTechnique() const;

    std::string mShaderDir;
    Preset mPreset;
    ShaderVariant mVariant;
    EffectSelection mEffects;
    std::optional<EffectSelection> mEffectOverride;
    std::map<uint32_t, Program> mPrograms;  // cache by ShaderVariant::key(), kProgramCacheEntries at most
    std::map<uint32_t, uint64_t> mProgramUse;  // last use of each cached program (mProgramClock)
    uint64_t mProgramClock = 0;
    std::map<int, Program> mCasePrograms;   // evaluateCases, by technique
    const Program* mProgram = nullptr;
    std::optional<Program> mCandidate, mReplaced;  // buildCandidate's, and what adoptCandidate replaced
    uint32_t mCandidateKey = 0, mReplacedKey = 0;
    std::vector<std::string> mShaderFiles;
    std::vector<std::string> mVertexFiles;

    GLuint mHeightTex = 0, mHeightMipsTex = 0, mAlbedoTex = 0, mGradientTex = 0, mNormalTex = 0;
    // Structures for cone / distance / maxmip, uploaded only when the technique needs them.
    HeightMap mHeightMap;
    Wrap mWrap = Wrap::Repeat;
    TechniqueResources mResources;
    GLuint mPyramidTex = 0, mConeTex = 0, mDistanceTex = 0;
    GLuint mPyramidBuf = 0;         // the pyramid's texels, viewed by mPyramidTex (a buffer texture)
    bool mPyramid2D = false;        // mPyramidTex is the 2D texture of the structures-2D variant
    bool mStructures2D = false;     // setStructures2D
    bool mPow2Walk = true;          // setPow2Walk
    GLuint mVao = 0, mVbo = 0, mIbo = 0;
    GLuint mParamsUbo = 0;  // TechniqueParamsBlock (core/technique_params.h), made with the first scene
    GLsizei mIndexCount = 0;
    GLuint mFbo = 0, mColorTex = 0, mUvToTex = 0, mEyeStepsTex = 0, mCostTex = 0, mFootprintTex = 0, mDepthTex = 0;
    bool mCountCost = false;
    void applyDrawBuffers() const;
    void drawScene(bool fragments);  // render (fragments) or warmUp (an empty scissor box)
    glm::ivec2 mFbSize{0, 0};      // the last frame's size: the lower-left corner of the targets
    glm::ivec2 mFbCapacity{0, 0};  // the targets' allocated size (the largest frame so far)
};

}  // namespace plab
