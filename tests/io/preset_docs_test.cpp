// docs/presets.md and tests/fuzz/preset.dict are written by hand but must say what the tables say
// (issue 26 item 2): the technique block's key table and the generators' table are generated here
// from core/technique_table.h and core/generators.h and must equal the docs' tables line for
// line (on a mismatch the test prints the lines to paste); every other block's numeric ranges in
// the docs are the key table's (io/preset_keys.h); every key, choice and generator name the reader
// knows is in the fuzzer's dictionary.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "io/preset_keys.h"

namespace plab::test {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// 0.05 (a float setting's float, shortest), 1.0 (a whole float), 8 (an integer one), 4294967295.
std::string number(double v, bool isFloat) {
    if (isFloat && v == std::floor(v) && std::abs(v) < 1e15) return fmt::format("{:.1f}", v);
    if (isFloat) return fmt::format("{}", float(v));
    return fmt::format("{}", v);
}

// The docs' spelling of a range end: 10⁶ for a power of ten from 10^4, with a true minus sign.
std::string rangeEnd(double v) {
    const double a = std::abs(v);
    const double k = std::log10(a);
    if (a >= 1e4 && k == std::floor(k)) {
        static const char* const kSup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
        std::string e;
        for (char c : std::to_string(int(k))) e += kSup[c - '0'];
        return std::string(v < 0 ? "−" : "") + "10" + e;
    }
    return std::string(v < 0 ? "−" : "") + fmt::format("{}", a);
}

std::string range(const ParamRange& r) { return "[" + rangeEnd(r.min) + ", " + rangeEnd(r.max) + "]"; }

// The lines of the Markdown table whose header line is `header`, up to the first line that is not
// a table row.
std::vector<std::string> tableAfter(const std::vector<std::string>& lines, const std::string& header,
                                    const std::string& section) {
    bool inSection = section.empty();
    for (size_t i = 0; i < lines.size(); ++i) {
        if (!section.empty() && lines[i].rfind("## ", 0) == 0) inSection = lines[i] == section;
        if (!inSection || lines[i] != header) continue;
        std::vector<std::string> rows;
        for (size_t k = i + 2; k < lines.size() && lines[k].rfind("| ", 0) == 0; ++k) rows.push_back(lines[k]);
        return rows;
    }
    return {};
}

void expectSameTable(const std::vector<std::string>& docs, const std::vector<std::string>& generated,
                     const std::string& what) {
    EXPECT_EQ(docs, generated) << what << " in docs/presets.md differs from the table; the table says:\n"
                               << [&] {
                                      std::string s;
                                      for (const std::string& l : generated) s += l + "\n";
                                      return s;
                                  }();
}

const fs::path kDocs = fs::path(PLAB_SOURCE_DIR) / "docs" / "presets.md";

TEST(PresetDocs, TheTechniqueKeyTableIsTheTechniqueTable) {
    std::vector<std::string> generated;
    std::string names;
    for (const TechniqueInfo& t : techniques()) names += std::string(names.empty() ? "" : ", ") + "`" + t.name + "`";
    generated.push_back(fmt::format("| `name` | string | `\"{}\"` | {} | the technique |",
                                    techniqueName(TechniqueSettings{}.kind), names));
    for (const SettingInfo& s : techniqueSettings()) {
        const bool isFloat = s.type == SettingType::Float;
        generated.push_back(fmt::format("| `{}` | {} | `{}` | {} | {} |", s.key, isFloat ? "number" : "integer",
                                        number(s.defaultValue(), isFloat), range(s.range), s.doc));
    }
    expectSameTable(tableAfter(linesOf(readText(kDocs)), "| key | type | default | range | meaning |", "## `technique`"),
                    generated, "the technique block's table");
}

TEST(PresetDocs, TheGeneratorTableIsTheGenerators) {
    std::vector<std::string> generated;
    for (const GeneratorInfo& g : generators()) {
        std::string params;
        for (const GeneratorParamInfo& p : g.params)
            params += fmt::format("{}`{}` ({}, {}–{}{})", params.empty() ? "" : ", ", p.key, number(p.defaultValue, false),
                                  number(p.min, false), number(p.max, false), p.integer ? ", whole" : "");
        generated.push_back(fmt::format("| `{}` | {} |", g.name, params));
    }
    expectSameTable(tableAfter(linesOf(readText(kDocs)), "| generator | parameters (default, range) |", ""), generated,
                    "the generators' table");
}

// Every other block: each numeric key's row in its section names the key table's range.
TEST(PresetDocs, EveryBlocksRangesAreTheKeyTables) {
    const std::vector<std::string> lines = linesOf(readText(kDocs));
    const PresetKeyTable& t = presetKeys();
    int checked = 0;
    for (const auto& [section, block] : {std::pair<std::string, const PresetBlock*>{"## `light`", &t.light},
                                         {"## `mesh`", &t.mesh},
                                         {"## `camera`", &t.camera},
                                         {"## `render`", &t.render}}) {
        const std::vector<std::string> rows = tableAfter(lines, "| key | type | default | range | meaning |", section);
        ASSERT_FALSE(rows.empty()) << section;
        for (const PresetKey& k : block->keys) {
            if (k.kind != KeyKind::Number && k.kind != KeyKind::Integer && k.kind != KeyKind::Vector &&
                k.kind != KeyKind::Integers)
                continue;
            const std::string start = "| `" + k.key + "` |";
            const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::string& r) { return r.rfind(start, 0) == 0; });
            ASSERT_NE(row, rows.end()) << section << ": no row for " << k.key;
            EXPECT_NE(row->find(range(k.range)), std::string::npos)
                << section << " " << k.key << ": the table's range is " << range(k.range) << "\n" << *row;
            ++checked;
        }
    }
    EXPECT_GE(checked, 12);
}

// Every key, choice and generator name the reader knows is a dictionary token of the fuzzer.
TEST(PresetDocs, TheFuzzDictionaryHoldsEveryNameTheReaderKnows) {
    const std::string dict = readText(fs::path(PLAB_SOURCE_DIR) / "tests" / "fuzz" / "preset.dict");
    std::set<std::string> tokens;
    for (const std::string& line : linesOf(dict)) {
        const size_t q = line.find("=\"");
        if (q == std::string::npos || line.empty() || line[0] == '#') continue;
        std::string value = line.substr(q + 2);
        if (!value.empty() && value.back() == '"') value.pop_back();
        // \"name\" in the file is the token "name" with its quotes.
        std::string unescaped;
        for (size_t i = 0; i < value.size(); ++i) {
            if (value[i] == '\\' && i + 1 < value.size()) ++i;
            unescaped += value[i];
        }
        tokens.insert(unescaped);
    }
    const PresetKeyTable& t = presetKeys();
    std::vector<const PresetBlock*> blocks = {&t.top,   &t.technique, &t.heightMapFile, &t.albedoFile, &t.albedoGenerator,
                                              &t.normalMap, &t.light, &t.mesh,          &t.camera,     &t.render,
                                              &t.check};
    for (const GeneratorInfo& g : generators()) blocks.push_back(t.heightMapGenerator(g.name));
    std::vector<std::string> missing;
    auto want = [&](const std::string& name) {
        if (!tokens.count("\"" + name + "\"")) missing.push_back(name);
    };
    for (const PresetBlock* b : blocks) {
        ASSERT_NE(b, nullptr);
        for (const PresetKey& k : b->keys) {
            want(k.key);
            for (const std::string& c : k.choices) want(c);
        }
    }
    for (const GeneratorInfo& g : generators()) want(g.name);
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    std::string list;
    for (const std::string& m : missing) list += " " + m;
    EXPECT_TRUE(missing.empty()) << "tests/fuzz/preset.dict lacks:" << list;
}

}  // namespace
}  // namespace plab::test
