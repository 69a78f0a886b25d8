// A linked GL program built from expanded sources; compile and link errors come back as messages
// at the author's file and line. Needs a current GL 4.5 context.
#pragma once

#include <stdexcept>

#include <string>
#include <vector>

#include <glad/gl.h>

#include "gl/shader_source.h"

namespace plab {

class Program {
public:
    Program() = default;
    ~Program();
    Program(Program&& other) noexcept;
    Program& operator=(Program&& other) noexcept;
    Program(const Program&) = delete;
    Program& operator=(const Program&) = delete;

    GLuint id() const { return mId; }
    bool valid() const { return mId != 0; }
    GLint uniform(const char* name) const { return glGetUniformLocation(mId, name); }

private:
    friend struct ProgramBuild;
    GLuint mId = 0;
};

// A variant that does not compile or link: the compiler's messages as data (file, line, severity,
// text), so the editor's log panel shows them as they came, not re-parsed from a string.
struct ShaderBuildError : std::runtime_error {
    ShaderBuildError(const std::string& what, std::vector<CompileMessage> compilerMessages)
        : std::runtime_error(what), messages(std::move(compilerMessages)) {}
    std::vector<CompileMessage> messages;
};

struct ProgramBuild {
    Program program;                        // valid() only on success
    std::vector<CompileMessage> messages;   // errors and warnings, mapped to files
    std::string log() const { return formatCompileMessages(messages); }
    static ProgramBuild build(const ExpandedSource& vertex, const ExpandedSource& fragment);
};

}  // namespace plab
