// Every shader variant the effect filter can produce, expanded (glslangValidator cannot see our
// #include mechanism), is checked by glslangValidator as GLSL 4.50 for OpenGL; its messages are
// mapped back to file:line through the #line table, like the driver's. The preprocessed source holds
// only kept effects. Also: a broken include reports the author's file and line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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

// Runs one glslangValidator over many files (one process per batch: spawning it per variant would
// dominate the time); returns its status and the output section of each file (glslang prints the
// file's path on a line of its own, then that file's messages).
int runGlslangBatch(const std::vector<fs::path>& files, std::map<std::string, std::string>& sections) {
    const fs::path log = files.front().string() + ".batch.log";
    std::string cmd = "glslangValidator";
    for (const auto& f : files) cmd += " " + f.string();
    cmd += " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(log);
    std::string line, current;
    while (std::getline(in, line)) {
        if (std::find(files.begin(), files.end(), fs::path(line)) != files.end()) {
            current = line;
            sections[current];
            continue;
        }
        if (!current.empty()) sections[current] += line + "\n";
    }
    return status;
}

std::string variantTag(const ShaderVariant& v) {
    char key[16];
    std::snprintf(key, sizeof key, "%05x", unsigned(v.key()));
    return std::string(techniqueName(v.technique)) + "_" + key;
}

// Every variant the effect filter can produce (core/variant.h allVariants: 1680 fragment sources
// on 2026-12-22, the filter_reads variants included), maxmip's and distance's again as
// structures-2D variants, and each technique's vertex stage, expanded and
// checked by glslang. Budget: about a minute on 2 cores (one glslang process per technique); the
// count and time are printed, never asserted.
TEST(Glslang, EveryVariantCompiles) {
    ASSERT_EQ(std::system("glslangValidator --version > /dev/null 2>&1"), 0) << "glslangValidator not installed";
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "glslang-variants";
    fs::remove_all(dir);
    fs::create_directories(dir);
    int compiled = 0;
    for (int t = 0; t < kTechniqueCount; ++t) {
        std::vector<fs::path> files;
        std::map<std::string, ExpandedSource> sources;
        std::vector<ShaderVariant> variants = allVariants(TechniqueKind(t));
        ASSERT_FALSE(variants.empty());
        // And the structures-2D variants (GLSL ES's, plab export --format glsl-es) of the techniques
        // whose code it changes (the pyramid and the patch corners: maxmip, distance).
        if (TechniqueKind(t) == TechniqueKind::Maxmip || TechniqueKind(t) == TechniqueKind::Distance) {
            const size_t n = variants.size();
            for (size_t i = 0; i < n; ++i) {
                ShaderVariant v = variants[i];
                v.structures2D = true;
                variants.push_back(v);
            }
        }
        // And maxmip's power-of-two walk (PLAB_POW2_REPEAT), in both structures flavours.
        if (TechniqueKind(t) == TechniqueKind::Maxmip) {
            const size_t n = variants.size();
            for (size_t i = 0; i < n; ++i) {
                ShaderVariant v = variants[i];
                v.pow2Repeat = true;
                variants.push_back(v);
            }
        }
        for (const ShaderVariant& v : variants) {
            const fs::path file = dir / (variantTag(v) + ".frag");
            sources[file.string()] = expandShader(shaderRoot(), "parallax.frag", v.defines());
            std::ofstream(file) << sources[file.string()].text;
            files.push_back(file);
        }
        const fs::path vert = dir / (std::string(techniqueName(TechniqueKind(t))) + ".vert");
        sources[vert.string()] = expandShader(shaderRoot(), "parallax.vert", variants.front().defines());
        std::ofstream(vert) << sources[vert.string()].text;
        files.push_back(vert);
        std::map<std::string, std::string> sections;
        const int status = runGlslangBatch(files, sections);
        EXPECT_EQ(status, 0) << techniqueName(TechniqueKind(t)) << ": some variant failed";
        for (const auto& f : files) {
            const std::string& out = sections[f.string()];
            EXPECT_EQ(out.find("ERROR"), std::string::npos)
                << f.filename().string() << ":\n" << formatCompileMessages(parseCompileLog(out, sources[f.string()].files));
        }
        EXPECT_EQ(sections.size(), files.size()) << "glslang reported on every file";
        compiled += int(files.size());
    }
    // The case-evaluation program (Renderer::evaluateCases) of every technique.
    for (int t = 0; t < kTechniqueCount; ++t) {
        const Defines defines{{"PLAB_TECHNIQUE", std::to_string(t)},
                              {"PLAB_STRUCTURES_2D", "0"},
                              {"PLAB_POW2_REPEAT", TechniqueKind(t) == TechniqueKind::Maxmip ? "1" : "0"}};
        for (const char* stage : {"vert", "frag"}) {
            const ExpandedSource src = expandShader(shaderRoot(), std::string("tests/grid.") + stage, defines);
            std::string out;
            const std::string tag = std::string("grid_") + techniqueName(TechniqueKind(t));
            EXPECT_EQ(runGlslang(src, stage, tag, out), 0) << tag << "." << stage << ":\n"
                                                           << formatCompileMessages(parseCompileLog(out, src.files));
            ++compiled;
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[glslang] %d stage sources compiled (%zu fragment variants) in %.1f s\n", compiled,
                allVariants().size(), seconds);
}

// The preprocessed source (glslang -E) holds only the kept effects' code: a variant without
// lighting has no light uniform or shading call; with lighting and self_shadow it has both.
TEST(Glslang, PreprocessedSourceHoldsOnlyKeptEffects) {
    auto preprocessed = [](const ShaderVariant& v, const std::string& tag) {
        const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "glslang";
        fs::create_directories(dir);
        const fs::path file = dir / (tag + ".frag");
        std::ofstream(file) << expandShader(shaderRoot(), "parallax.frag", v.defines()).text;
        const fs::path out = dir / (tag + ".E.txt");
        EXPECT_EQ(std::system(("glslangValidator -E " + file.string() + " > " + out.string() + " 2>&1").c_str()), 0);
        std::ifstream in(out);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    Preset p;
    p.technique.kind = TechniqueKind::Pom;
    p.technique.heightScale = 0.05f;
    p.wrap = Wrap::Clamp;
    p.effects = {"lighting", "self_shadow", "silhouette_clip", "depth_offset", "lod_fade"};
    const std::string lit = preprocessed(variantForPreset(p), "pre_lit");
    p.light.reset();
    const ShaderVariant unlitVariant = variantForPreset(p);
    EXPECT_FALSE(unlitVariant.has(Effect::Lighting));
    const std::string unlit = preprocessed(unlitVariant, "pre_unlit");
    for (const char* word : {"uLightDirection", "uLightColor", "uAmbient", "uHeightGradient", "plabBlinnPhong",
                             "plabSelfShadow", "uShadowSteps"}) {
        EXPECT_NE(lit.find(word), std::string::npos) << word << " missing from the lit variant";
        EXPECT_EQ(unlit.find(word), std::string::npos) << word << " left in the unlit variant";
    }
    for (const char* word : {"plabOutsideMap", "gl_FragDepth", "plabLodFade", "depth_greater"})
        EXPECT_NE(unlit.find(word), std::string::npos) << word << " (kept) missing";
    p.effects = {"lighting"};
    const std::string plain = preprocessed(variantForPreset(p), "pre_plain");
    for (const char* word : {"plabOutsideMap", "gl_FragDepth", "plabLodFade", "plabDebugColor", "uShadowSteps"})
        EXPECT_EQ(plain.find(word), std::string::npos) << word << " left in the effect-free variant";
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

// An error in parallax.frag after the effect includes is reported at its own line whichever
// effects the variant keeps (an #include skipped by #if would also skip the #line marker after it).
TEST(Glslang, ErrorLinesSurviveSkippedEffects) {
    const fs::path root = fs::path(PLAB_TEST_OUTPUT_DIR) / "glslang-effect-lines";
    fs::remove_all(root);
    fs::copy(shaderRoot(), root, fs::copy_options::recursive);
    std::ifstream in(root / "parallax.frag");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string frag = ss.str();
    const size_t main = frag.find("void main() {");
    ASSERT_NE(main, std::string::npos);
    const int brokenLine = int(std::count(frag.begin(), frag.begin() + ptrdiff_t(main), '\n')) + 2;
    frag.insert(frag.find('\n', main) + 1, "    this is not glsl;\n");
    std::ofstream(root / "parallax.frag") << frag;
    ShaderVariant none, all;
    none.technique = all.technique = TechniqueKind::Pom;
    all.effects = kAllEffects;
    all.depthLayout = DepthLayout::Greater;
    ShaderVariant debug = none;
    debug.debug = DebugView::Steps;
    for (const ShaderVariant& v : {none, all, debug}) {
        const ExpandedSource src = expandShader(root.string(), "parallax.frag", v.defines());
        std::string out;
        EXPECT_NE(runGlslang(src, "frag", "effect_lines_" + std::to_string(v.key()), out), 0);
        bool found = false;
        for (const auto& m : parseCompileLog(out, src.files))
            found = found || (m.file == "parallax.frag" && m.line == brokenLine && m.severity == "error");
        EXPECT_TRUE(found) << "key " << v.key() << ": expected parallax.frag:" << brokenLine << "\n" << out;
    }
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

namespace plab::test {
namespace {

// An #include inside a skipped #if block must not shift the lines reported after the block.
TEST(ShaderSource, LinesStayRightAfterASkippedConditionalInclude) {
    const fs::path root = fs::path(PLAB_TEST_OUTPUT_DIR) / "conditional-include";
    fs::create_directories(root);
    std::ofstream(root / "lib.glsl") << "// lib\n// two\n// three\n";
    std::ofstream(root / "main.frag") << "// main\n#if 0\n#include \"lib.glsl\"\n#endif\nout vec4 c;\n"
                                         "void main() { c = vec4(broken); }\n";
    const ExpandedSource src = expandShader(root.string(), "main.frag", {});
    std::string out;
    EXPECT_NE(runGlslang(src, "frag", "conditional", out), 0);
    bool found = false;
    for (const auto& m : parseCompileLog(out, src.files)) found = found || (m.file == "main.frag" && m.line == 6);
    EXPECT_TRUE(found) << out;
}

}  // namespace
}  // namespace plab::test
