// A linked GL program built from expanded sources; compile and link errors come back as messages
// at the author's file and line. Needs a current GL 4.5 context.
#pragma once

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

struct ProgramBuild {
    Program program;                        // valid() only on success
    std::vector<CompileMessage> messages;   // errors and warnings, mapped to files
    std::string log() const { return formatCompileMessages(messages); }
    static ProgramBuild build(const ExpandedSource& vertex, const ExpandedSource& fragment);
};

}  // namespace plab
