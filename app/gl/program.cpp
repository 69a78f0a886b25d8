// Compiling and linking, with logs parsed back through each stage's source table.
#include "gl/program.h"

#include <utility>

namespace plab {

Program::~Program() {
    if (mId) glDeleteProgram(mId);
}
Program::Program(Program&& other) noexcept : mId(std::exchange(other.mId, 0)) {}
Program& Program::operator=(Program&& other) noexcept {
    if (this != &other) {
        if (mId) glDeleteProgram(mId);
        mId = std::exchange(other.mId, 0);
    }
    return *this;
}

static std::string shaderLog(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(length > 0 ? length : 0), '\0');
    if (length > 0) glGetShaderInfoLog(shader, length, nullptr, log.data());
    while (!log.empty() && log.back() == '\0') log.pop_back();
    return log;
}

static GLuint compile(GLenum stage, const ExpandedSource& source, std::vector<CompileMessage>& messages, bool& ok) {
    GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint status = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &status);
    for (auto& m : parseCompileLog(shaderLog(shader), source.files)) messages.push_back(std::move(m));
    ok = ok && status == GL_TRUE;
    return shader;
}

ProgramBuild ProgramBuild::build(const ExpandedSource& vertex, const ExpandedSource& fragment) {
    ProgramBuild result;
    bool ok = true;
    GLuint vs = compile(GL_VERTEX_SHADER, vertex, result.messages, ok);
    GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, result.messages, ok);
    if (ok) {
        GLuint id = glCreateProgram();
        glAttachShader(id, vs);
        glAttachShader(id, fs);
        glLinkProgram(id);
        GLint status = 0;
        glGetProgramiv(id, GL_LINK_STATUS, &status);
        if (status == GL_TRUE) {
            result.program.mId = id;
        } else {
            GLint length = 0;
            glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length);
            std::string log(size_t(length > 0 ? length : 0), '\0');
            if (length > 0) glGetProgramInfoLog(id, length, nullptr, log.data());
            result.messages.push_back({"", 0, "error", "link: " + log});
            glDeleteProgram(id);
        }
    }
    glDeleteShader(vs);
    glDeleteShader(fs);
    return result;
}

}  // namespace plab
