// Reproducers the libFuzzer target fuzz_shader_include found (tests/fuzz/regressions/
// fuzz_shader_include/, tests/fuzz/README.md), replayed through the compile-log parser the way the
// target feeds it: an input with five NULs carries its log after the fifth, one without is all log.
// A log line whose numbers do not fit an int made std::stoul / std::stoi throw out_of_range out of
// parseCompileLog; such a line names "<source N>" (index too big) or stays unparsed (line too big).
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "gl/shader_source.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

fs::path regressions() { return fs::path(PLAB_SOURCE_DIR) / "tests/fuzz/regressions/fuzz_shader_include"; }

std::string bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The log part of a fuzz_shader_include input.
std::string logOf(const std::string& input) {
    size_t start = 0;
    for (int k = 0; k < 5; ++k) {
        const size_t nul = input.find('\0', start);
        if (nul == std::string::npos) return input;
        start = nul + 1;
    }
    return input.substr(start);
}

const std::vector<std::string> kFiles{"<preamble>", "main.frag"};

TEST(ShaderSourceFuzzRegressions, EveryReproducerParses) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(regressions())) {
        SCOPED_TRACE(entry.path().filename().string());
        std::vector<CompileMessage> messages;
        EXPECT_NO_THROW(messages = parseCompileLog(logOf(bytesOf(entry.path())), kFiles));
        EXPECT_FALSE(messages.empty());
        EXPECT_NO_THROW(formatCompileMessages(messages));
        ++count;
    }
    EXPECT_GE(count, 4);
}

TEST(ShaderSourceFuzzRegressions, SourceIndexBeyondUnsignedLongIsNamedNotThrown) {
    const auto messages = parseCompileLog(bytesOf(regressions() / "crash-stoul-source-index-overflow"), kFiles);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].file, "<source 30000000000000000000>");
    EXPECT_EQ(messages[0].line, 2);
    EXPECT_EQ(messages[0].severity, "error");
}

TEST(ShaderSourceFuzzRegressions, LineNumberBeyondIntLeavesTheLineUnparsed) {
    for (const char* name : {"crafted-mesa-line-overflow", "crafted-glslang-line-overflow"}) {
        SCOPED_TRACE(name);
        std::string log = bytesOf(regressions() / name);
        const auto messages = parseCompileLog(log, kFiles);
        ASSERT_EQ(messages.size(), 1u);
        EXPECT_EQ(messages[0].file, "");
        EXPECT_EQ(messages[0].line, 0);
        while (!log.empty() && log.back() == '\n') log.pop_back();
        EXPECT_EQ(messages[0].text, log);
    }
}

}  // namespace
}  // namespace plab::test
