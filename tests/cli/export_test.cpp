// `plab export` and `plab schema` end to end: the written shader, the refusal to write over the
// preset, a bad format and a bad preset (exit 2, one line), and `plab schema -o` writing what
// docs/preset.schema.json holds. The shader's content is tested in tests/gl/export_test.cpp.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::test::readFile;
using plab::test::runPlab;

std::string preset(const std::string& name) { return plab::test::presetPath(name); }

size_t lineCount(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(CliExport, WritesTheShaderAndNeverThePreset) {
    const fs::path dir = plab::test::scratchDir("cli-export", "writes");
    const fs::path out = dir / "maxmip.frag";
    const auto r = runPlab("export " + preset("maxmip_pillars.json") + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string text = readFile(out);
    EXPECT_EQ(text.rfind("#version 450 core\n", 0), 0u);
    EXPECT_NE(text.find("// Technique: maxmip"), std::string::npos);

    // -o naming the preset itself (also through another spelling of its path): refused, untouched.
    const fs::path copy = dir / "p.json";
    fs::copy_file(preset("default.json"), copy);
    const std::string before = readFile(copy);
    for (const std::string& target : {copy.string(), (dir / "." / "p.json").string()}) {
        const auto same = runPlab("export " + copy.string() + " -o " + target);
        EXPECT_EQ(same.status, 2) << same.out;
        EXPECT_NE(same.out.find("is the preset itself"), std::string::npos) << same.out;
        EXPECT_EQ(lineCount(same.out), 1u) << same.out;
    }
    EXPECT_EQ(readFile(copy), before);

    const auto format = runPlab("export " + copy.string() + " -o " + (dir / "x.spv").string() + " --format vulkan");
    EXPECT_EQ(format.status, 2) << format.out;
    EXPECT_NE(format.out.find("--format vulkan: unknown format (known: glsl, glsl-es, spirv, hlsl, msl)"),
              std::string::npos)
        << format.out;
    EXPECT_EQ(lineCount(format.out), 1u) << format.out;
    EXPECT_FALSE(fs::exists(dir / "x.spv"));

    const auto missing = runPlab("export " + (dir / "none.json").string() + " -o " + (dir / "y.frag").string());
    EXPECT_EQ(missing.status, 2) << missing.out;
    EXPECT_EQ(lineCount(missing.out), 1u) << missing.out;
    EXPECT_FALSE(fs::exists(dir / "y.frag"));
}

TEST(CliSchema, WritesTheCommittedSchema) {
    const fs::path dir = plab::test::scratchDir("cli-export", "schema");
    const auto r = runPlab("schema -o " + (dir / "s.json").string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(readFile(dir / "s.json"), readFile(fs::path(PLAB_SOURCE_DIR) / "docs" / "preset.schema.json"));
    const auto printed = runPlab("schema");
    EXPECT_EQ(printed.status, 0);
    EXPECT_EQ(printed.out, readFile(dir / "s.json"));
}

}  // namespace
