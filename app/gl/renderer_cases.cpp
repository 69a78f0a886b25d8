// Renderer::evaluateCases: the technique on given (To, E) fragments instead of a rasterised mesh
// (shaders/tests/grid.{vert,frag}); one fragment per case, results read back from an RGBA32F row.
#include <stdexcept>

#include <fmt/format.h>

#include "gl/renderer.h"

namespace plab {

std::vector<Renderer::CaseResult> Renderer::evaluateCases(const std::vector<glm::vec2>& To,
                                                          const std::vector<glm::vec3>& eyeTS,
                                                          const std::vector<glm::vec4>& footprints) {
    if (!mHeightTex) throw std::logic_error("Renderer::evaluateCases before setScene");
    if (To.size() != eyeTS.size() || (!footprints.empty() && footprints.size() != To.size()))
        throw std::invalid_argument("evaluateCases: To, E and the footprints differ in length");
    std::vector<CaseResult> results(To.size());
    if (To.empty()) return results;
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (To.size() > size_t(maxSize)) throw std::invalid_argument("evaluateCases: too many cases for one row");

    const int technique = int(mPreset.technique.kind);
    // The structures as uploaded, and the maxmip walk the map takes (setView).
    const int caseKey = technique | (mVariant.structures2D ? 0x100 : 0) | (mVariant.pow2Repeat ? 0x200 : 0);
    auto it = mCasePrograms.find(caseKey);
    if (it == mCasePrograms.end()) {
        const Defines defines{{"PLAB_TECHNIQUE", std::to_string(technique)},
                              {"PLAB_STRUCTURES_2D", mVariant.structures2D ? "1" : "0"},
                              {"PLAB_POW2_REPEAT", mVariant.pow2Repeat ? "1" : "0"}};
        ProgramBuild build = ProgramBuild::build(expandShader(mShaderDir, "tests/grid.vert", defines),
                                                 expandShader(mShaderDir, "tests/grid.frag", defines));
        if (!build.program.valid())
            throw std::runtime_error(fmt::format("case program for technique {} does not build:\n{}", technique,
                                                 build.log()));
        it = mCasePrograms.emplace(caseKey, std::move(build.program)).first;
    }
    const Program& program = it->second;

    const auto n = GLsizei(To.size());
    std::vector<float> cases(size_t(n) * 3 * 4, 0.0f);
    for (size_t k = 0; k < To.size(); ++k) {
        cases[k * 4 + 0] = To[k].x;
        cases[k * 4 + 1] = To[k].y;
        const size_t e = (size_t(n) + k) * 4;  // row 1
        cases[e + 0] = eyeTS[k].x;
        cases[e + 1] = eyeTS[k].y;
        cases[e + 2] = eyeTS[k].z;
        if (footprints.empty()) continue;
        const size_t f = (2 * size_t(n) + k) * 4;  // row 2
        for (int c = 0; c < 4; ++c) cases[f + size_t(c)] = footprints[k][c];
    }
    GLuint caseTex = 0, outTex = 0, fbo = 0, vao = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &caseTex);
    glTextureStorage2D(caseTex, 1, GL_RGBA32F, n, 3);
    glTextureSubImage2D(caseTex, 0, 0, 0, n, 3, GL_RGBA, GL_FLOAT, cases.data());
    glCreateTextures(GL_TEXTURE_2D, 1, &outTex);
    glTextureStorage2D(outTex, 1, GL_RGBA32F, n, 1);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, outTex, 0);
    glCreateVertexArrays(1, &vao);

    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, n, 1);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(program.id());
    applyTechnique();
    glBindTextureUnit(6, caseTex);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<float> out(size_t(n) * 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, n, 1, GL_RGBA, GL_FLOAT, out.data());
    const GLenum err = glGetError();

    glBindVertexArray(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &outTex);
    glDeleteTextures(1, &caseTex);
    if (err != GL_NO_ERROR) throw std::runtime_error(fmt::format("GL error 0x{:x} in evaluateCases", unsigned(err)));
    for (size_t k = 0; k < To.size(); ++k) results[k] = {{out[k * 4], out[k * 4 + 1]}, int(out[k * 4 + 2]), int(out[k * 4 + 3])};
    return results;
}

}  // namespace plab
