// The GLSL assembler (app/gl/shader_source.h). The input is split at NUL bytes into up to five
// files written under a scratch shader root -- main.frag, a.glsl, b.glsl, lib/c.glsl,
// lib/d.glsl -- and main.frag is expanded (#include, #line, defines); whatever follows a fifth NUL
// is a compiler log. The log (or, without one, the whole input) goes to parseCompileLog with the
// expansion's file table, then formatCompileMessages. ShaderSourceError is the documented refusal
// (cycles, missing files, depth over 16); anything else escaping, or a sanitizer report, is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.h"
#include "gl/shader_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const char* const kNames[] = {"main.frag", "a.glsl", "b.glsl", "lib/c.glsl", "lib/d.glsl"};
    constexpr size_t kFiles = sizeof(kNames) / sizeof(kNames[0]);
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::vector<std::string_view> parts;
    size_t start = 0;
    while (parts.size() < kFiles) {
        const size_t nul = bytes.find('\0', start);
        parts.push_back(bytes.substr(start, nul == std::string_view::npos ? std::string_view::npos : nul - start));
        if (nul == std::string_view::npos) {
            start = bytes.size() + 1;
            break;
        }
        start = nul + 1;
    }
    const bool hasLog = start <= bytes.size();
    const std::string log(hasLog ? bytes.substr(start) : bytes);

    const std::filesystem::path root = plab::fuzz::scratch() / "shaders";
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
    for (size_t k = 0; k < parts.size(); ++k) plab::fuzz::writeFile(root / kNames[k], parts[k]);

    std::vector<std::string> files{"<preamble>", "main.frag"};
    try {
        plab::ExpandedSource expanded = plab::expandShader(root.string(), "main.frag", {{"PLAB_FUZZ", "1"}});
        files = std::move(expanded.files);
    } catch (const plab::ShaderSourceError&) {
    }
    (void)plab::formatCompileMessages(plab::parseCompileLog(log, files));
    return 0;
}
