// Every shader variant, expanded (glslangValidator cannot see our #include mechanism), is checked by
// glslangValidator as GLSL 4.50 for OpenGL; its messages are mapped back to file:line through the
// #line table, like the driver's. Also: a broken include reports the author's file and line.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/variant.h"
#include "gl/shader_source.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

std::string shaderRoot() { return std::string(PLAB_SOURCE_DIR) + "/shaders"; }

// Runs glslangValidator on `source` as `stage` (vert/frag); returns its exit status and output.
int runGlslang(const ExpandedSource& source, const std::string& stage, const std::string& tag, std::string& output) {
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "glslang";
    fs::create_directories(dir);
    const fs::path file = dir / (tag + "." + stage);
    std::ofstream(file) << source.text;
    const fs::path log = dir / (tag + "." + stage + ".log");
    const std::string cmd = "glslangValidator " + file.string() + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    output = ss.str();
    return status;
}

TEST(Glslang, EveryVariantCompiles) {
    ASSERT_EQ(std::system("glslangValidator --version > /dev/null 2>&1"), 0) << "glslangValidator not installed";
    int compiled = 0;
    for (int t = 0; t < kTechniqueCount; ++t)
        for (bool lighting : {false, true}) {
            const ShaderVariant v{TechniqueKind(t), lighting};
            const std::string tag = std::string(techniqueName(v.technique)) + (lighting ? "_lit" : "_unlit");
            for (const char* stage : {"vert", "frag"}) {
                const ExpandedSource src = expandShader(shaderRoot(), std::string("parallax.") + stage, v.defines());
                std::string out;
                const int status = runGlslang(src, stage, tag, out);
                EXPECT_EQ(status, 0) << tag << "." << stage << ":\n"
                                     << formatCompileMessages(parseCompileLog(out, src.files));
                ++compiled;
            }
        }
    // The case-evaluation program (Renderer::evaluateCases) of every technique.
    for (int t = 0; t < kTechniqueCount; ++t) {
        const Defines defines{{"PLAB_TECHNIQUE", std::to_string(t)}};
        for (const char* stage : {"vert", "frag"}) {
            const ExpandedSource src = expandShader(shaderRoot(), std::string("tests/grid.") + stage, defines);
            std::string out;
            const std::string tag = std::string("grid_") + techniqueName(TechniqueKind(t));
            EXPECT_EQ(runGlslang(src, stage, tag, out), 0) << tag << "." << stage << ":\n"
                                                           << formatCompileMessages(parseCompileLog(out, src.files));
            ++compiled;
        }
    }
    std::printf("[glslang] %d stage sources compiled\n", compiled);
}

TEST(Glslang, ErrorsPointAtTheAuthorsFileAndLine) {
    // A scratch shader tree: main.frag includes lib.glsl, whose line 3 is broken.
    const fs::path root = fs::path(PLAB_TEST_OUTPUT_DIR) / "glslang-broken";
    fs::create_directories(root / "sub");
    std::ofstream(root / "main.frag") << "// main\n#include \"sub/lib.glsl\"\nout vec4 c;\nvoid main() { c = f(); }\n";
    std::ofstream(root / "sub/lib.glsl") << "// lib\nvec4 f() {\n    return undefinedThing;\n}\n";
    const ExpandedSource src = expandShader(root.string(), "main.frag", {});
    std::string out;
    EXPECT_NE(runGlslang(src, "frag", "broken", out), 0);
    const auto messages = parseCompileLog(out, src.files);
    bool found = false;
    for (const auto& m : messages) found = found || (m.file == "sub/lib.glsl" && m.line == 3 && m.severity == "error");
    EXPECT_TRUE(found) << formatCompileMessages(messages);
}

TEST(ShaderSource, MissingIncludeNamesTheIncludingLine) {
    const fs::path root = fs::path(PLAB_TEST_OUTPUT_DIR) / "missing-include";
    fs::create_directories(root);
    std::ofstream(root / "a.frag") << "// a\n\n#include \"nope.glsl\"\n";
    try {
        expandShader(root.string(), "a.frag", {});
        FAIL() << "expected ShaderSourceError";
    } catch (const ShaderSourceError& e) {
        EXPECT_NE(std::string(e.what()).find("a.frag:3: #include \"nope.glsl\""), std::string::npos) << e.what();
    }
}

TEST(ShaderSource, IncludeCycleIsRefused) {
    const fs::path root = fs::path(PLAB_TEST_OUTPUT_DIR) / "include-cycle";
    fs::create_directories(root);
    std::ofstream(root / "a.glsl") << "#include \"b.glsl\"\n";
    std::ofstream(root / "b.glsl") << "#include \"a.glsl\"\n";
    EXPECT_THROW(expandShader(root.string(), "a.glsl", {}), ShaderSourceError);
}

TEST(ShaderSource, ParsesMesaAndGlslangLogs) {
    const std::vector<std::string> files{"<preamble>", "parallax.frag", "techniques/march.glsl"};
    const auto mesa = parseCompileLog("2:41(7): error: `zz' undeclared\n", files);
    ASSERT_EQ(mesa.size(), 1u);
    EXPECT_EQ(mesa[0].file, "techniques/march.glsl");
    EXPECT_EQ(mesa[0].line, 41);
    const auto glslang = parseCompileLog("ERROR: 1:12: 'x' : undeclared identifier\n", files);
    ASSERT_EQ(glslang.size(), 1u);
    EXPECT_EQ(glslang[0].file, "parallax.frag");
    EXPECT_EQ(glslang[0].line, 12);
    EXPECT_EQ(glslang[0].severity, "error");
}

}  // namespace
}  // namespace plab::test
