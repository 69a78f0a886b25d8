// #include expansion with #line source indices, and compiler-log parsing back to file:line.
#include "gl/shader_source.h"

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

namespace plab {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxIncludeDepth = 16;

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct Expander {
    fs::path root;
    const SourceOverrides* overrides = nullptr;
    ExpandedSource out;
    std::vector<std::string> stack;

    int indexOf(const std::string& rel, const std::string& abs) {
        for (size_t k = 0; k < out.files.size(); ++k)
            if (out.files[k] == rel) return int(k);
        out.files.push_back(rel);
        out.paths.push_back(abs);
        return int(out.files.size() - 1);
    }

    void expand(const std::string& rel, const std::string& from, int fromLine) {
        const fs::path abs = root / rel;
        std::error_code ec;
        const auto overridden = overrides->find(rel);
        if (overridden == overrides->end() && !fs::is_regular_file(abs, ec)) {
            if (from.empty()) throw ShaderSourceError(fmt::format("{}: shader not found", abs.string()));
            throw ShaderSourceError(fmt::format("{}:{}: #include \"{}\": file not found under {}", from, fromLine,
                                                rel, root.string()));
        }
        if (std::find(stack.begin(), stack.end(), rel) != stack.end())
            throw ShaderSourceError(fmt::format("{}:{}: #include \"{}\" is an include cycle", from, fromLine, rel));
        if (int(stack.size()) >= kMaxIncludeDepth)
            throw ShaderSourceError(fmt::format("{}:{}: #include nested deeper than {}", from, fromLine,
                                                kMaxIncludeDepth));
        const int index = indexOf(rel, fs::weakly_canonical(abs).string());
        stack.push_back(rel);
        std::istringstream lines(overridden != overrides->end() ? overridden->second : readText(abs));
        std::string line;
        int number = 0;
        out.text += fmt::format("#line 1 {}\n", index);
        static const std::regex includeRe(R"(^\s*#\s*include\s+\"([^\"]+)\"\s*(//.*)?$)");
        // An #include inside a conditional block that is skipped takes its #line markers with it,
        // so the line count would drift from there on: re-state the position after every #else,
        // #elif and #endif, which the preprocessor always reads when the enclosing block is live.
        static const std::regex conditionalEndRe(R"(^\s*#\s*(endif|else|elif)\b.*$)");
        std::smatch m;
        while (std::getline(lines, line)) {
            ++number;
            if (std::regex_match(line, m, includeRe)) {
                expand(m[1].str(), rel, number);
                out.text += fmt::format("#line {} {}\n", number + 1, index);
            } else {
                out.text += line;
                out.text += '\n';
                if (std::regex_match(line, conditionalEndRe)) out.text += fmt::format("#line {} {}\n", number + 1, index);
            }
        }
        stack.pop_back();
    }
};

}  // namespace

ExpandedSource expandShader(const std::string& root, const std::string& file, const Defines& defines,
                            const SourceOverrides& overrides) {
    Expander e;
    e.root = fs::path(root);
    e.overrides = &overrides;
    e.out.files.push_back("<preamble>");
    e.out.paths.push_back("");
    e.out.text = "#version 450 core\n";
    for (const auto& [name, value] : defines) e.out.text += fmt::format("#define {} {}\n", name, value);
    e.expand(file, "", 0);
    return e.out;
}

std::vector<CompileMessage> parseCompileLog(const std::string& log, const std::vector<std::string>& files) {
    // Mesa:    "0:12(5): error: ..."          glslang: "ERROR: 0:12: ..."  / "WARNING: 0:12: ..."
    static const std::regex mesaRe(R"(^\s*(\d+):(\d+)\(\d+\):\s*(error|warning)\s*:?\s*(.*)$)");
    static const std::regex glslangRe(R"(^\s*(ERROR|WARNING):\s*(\d+):(\d+):\s*(.*)$)");
    std::vector<CompileMessage> messages;
    std::istringstream lines(log);
    std::string line;
    std::smatch m;
    // The log's digits as an int; nullopt when they do not fit (a log line like
    // "30000000000000000000:2(5): error" made std::stoul throw out of here; found by fuzzing).
    auto number = [](const std::string& digits) -> std::optional<int> {
        int value = 0;
        const char* end = digits.data() + digits.size();
        const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
        if (ec != std::errc() || ptr != end) return std::nullopt;
        return value;
    };
    auto fileName = [&](const std::string& idx) {
        const std::optional<int> k = number(idx);
        return k && size_t(*k) < files.size() ? files[size_t(*k)] : fmt::format("<source {}>", idx);
    };
    std::optional<int> lineNumber;
    while (std::getline(lines, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        CompileMessage msg;
        // A line number that does not fit an int leaves the line unparsed (file "", line 0).
        if (std::regex_match(line, m, mesaRe) && (lineNumber = number(m[2].str()))) {
            msg = {fileName(m[1].str()), *lineNumber, m[3].str(), m[4].str()};
        } else if (std::regex_match(line, m, glslangRe) && (lineNumber = number(m[3].str()))) {
            msg = {fileName(m[2].str()), *lineNumber, m[1].str() == "ERROR" ? "error" : "warning", m[4].str()};
        } else {
            msg = {"", 0, line.find("rror") != std::string::npos ? "error" : "info", line};
        }
        messages.push_back(std::move(msg));
    }
    return messages;
}

std::string formatCompileMessages(const std::vector<CompileMessage>& messages) {
    std::string out;
    for (const auto& m : messages) {
        if (m.file.empty()) out += fmt::format("{}\n", m.text);
        else out += fmt::format("{}:{}: {}: {}\n", m.file, m.line, m.severity, m.text);
    }
    return out;
}

std::string findShaderDir(const std::optional<std::string>& option) {
    std::error_code ec;
    auto ok = [&](const fs::path& p) { return fs::is_regular_file(p / "parallax.frag", ec); };
    if (option) {
        if (!ok(*option)) throw ShaderSourceError(fmt::format("--shaders {}: no parallax.frag there", *option));
        return *option;
    }
    if (const char* env = std::getenv("PLAB_SHADERS"); env && *env) {
        if (!ok(env)) throw ShaderSourceError(fmt::format("PLAB_SHADERS={}: no parallax.frag there", env));
        return env;
    }
#ifdef PLAB_SOURCE_SHADERS_DIR
    if (ok(PLAB_SOURCE_SHADERS_DIR)) return PLAB_SOURCE_SHADERS_DIR;
#endif
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec && ok(exe.parent_path() / "shaders")) return (exe.parent_path() / "shaders").string();
    throw ShaderSourceError("cannot find the shaders: pass --shaders DIR or set PLAB_SHADERS");
}

}  // namespace plab
