// GLSL source assembly: `#include "path"` expansion (paths relative to the shader root), a define
// preamble per variant, and `#line N SOURCE_INDEX` markers with a table of source indices to file
// names, so compiler messages (Mesa's `7:11(26): error` and glslang's `ERROR: 7:11:`) are reported
// at the author's file and line. File access only; no GL calls.
#pragma once

#include "core/error.h"

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace plab {

struct ShaderSourceError : ErrorOf<ErrorKind::BadInput, true> {  // core/error.h
    using ErrorOf::ErrorOf;
};

struct ExpandedSource {
    std::string text;                // complete GLSL, #version first
    std::vector<std::string> files;  // source index -> path relative to the root; 0 = "<preamble>"
    std::vector<std::string> paths;  // absolute paths of every file read (for hot reload)
};

using Defines = std::vector<std::pair<std::string, std::string>>;
// Text standing in for a file (path relative to the root) wherever it is included: `plab export`
// replaces the parameter block by constants (gl/shader_export.h).
using SourceOverrides = std::map<std::string, std::string, std::less<>>;

// Expands `file` (relative to `root`) with `#version 450 core`, then `defines`, then the file.
// Include cycles, missing files and an #include depth over 16 are ShaderSourceError naming the
// including file and line.
ExpandedSource expandShader(const std::string& root, const std::string& file, const Defines& defines,
                            const SourceOverrides& overrides = {});

struct CompileMessage {
    std::string file;  // as in ExpandedSource::files, or "" when the log line named none
    int line = 0;
    std::string severity;  // "error" or "warning"
    std::string text;
};
// Parses Mesa and glslang logs; lines it cannot parse are kept with file "" and line 0.
std::vector<CompileMessage> parseCompileLog(const std::string& log, const std::vector<std::string>& files);
// "file:line: severity: text" lines.
std::string formatCompileMessages(const std::vector<CompileMessage>& messages);

// Where the shaders are: `option` (--shaders), else $PLAB_SHADERS, else the source tree's shaders/
// this binary was built from, else `shaders/` next to the executable. Throws when none exists.
std::string findShaderDir(const std::optional<std::string>& option);

}  // namespace plab
