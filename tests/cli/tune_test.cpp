// `plab tune`: the setting it chooses meets the budget and no cheaper one does (read back from the
// table it prints), the tuned preset loads with that setting, and a budget nothing meets or a bad
// one is one line with its exit code.
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/technique_table.h"
#include "io/preset_io.h"
#include "measure/measure.h"
#include "run_command.h"
#include "test_paths.h"

namespace {

struct Row {
    bool chosen = false;
    std::string technique, setting;
    double p99 = 0, fetches = 0, iterations = 0;
    bool meets = false;
};

std::vector<Row> tableOf(const std::string& out) {
    std::vector<Row> rows;
    const std::regex row(R"(^(\*?)\s*(\w+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(yes|no)$)");
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (!std::regex_match(line, m, row)) continue;
        rows.push_back({m[1] == "*", m[2], m[3], std::stod(m[4]), std::stod(m[5]), std::stod(m[6]), m[7] == "yes"});
    }
    return rows;
}

TEST(Tune, ChoosesTheCheapestSettingThatMeetsTheBudgetAndWritesIt) {
    const auto dir = plab::test::scratchDir("tune", "smooth");
    const std::string out = (dir / "tuned.json").string();
    const plab::test::CommandOutput r = plab::test::runPlab(fmt::format(
        "tune {} --max-error 0.5 --size 64x64 --band 10 -o {}", plab::test::presetPath("bench/smooth.json"), out));
    ASSERT_EQ(r.status, 0) << r.out;
    const std::vector<Row> rows = tableOf(r.out);
    ASSERT_EQ(rows.size(), plab::benchSweep(false).size()) << r.out;
    const Row* chosen = nullptr;
    for (const Row& row : rows)
        if (row.chosen) chosen = &row;
    ASSERT_NE(chosen, nullptr) << r.out;
    EXPECT_TRUE(chosen->meets);
    EXPECT_LE(chosen->p99, 0.5);
    for (const Row& row : rows) {
        EXPECT_EQ(row.meets, row.p99 <= 0.5) << row.technique << " " << row.setting;
        if (row.meets) {
            EXPECT_GE(row.fetches, chosen->fetches) << row.technique << " " << row.setting << " is cheaper";
        }
    }
    EXPECT_NE(r.out.find("elevation 35, 45, 55"), std::string::npos) << r.out;  // the preset's 45 +/- 10
    // The written preset is the original with the chosen technique and setting.
    const plab::Preset tuned = plab::loadPreset(out);
    const plab::Preset original = plab::loadPreset(plab::test::presetPath("bench/smooth.json"));
    EXPECT_EQ(plab::techniqueName(tuned.technique.kind), chosen->technique);
    for (const plab::SettingInfo& s : plab::techniqueSettings())
        if (s.role == plab::SettingRole::Steps && chosen->setting.find(std::string(s.key) + "=") == std::string::npos) {
            EXPECT_EQ(s.get(tuned.technique), s.get(original.technique)) << s.key << " changed but was not tuned";
        }
    EXPECT_EQ(tuned.technique.heightScale, original.technique.heightScale);
    EXPECT_EQ(tuned.camera.elevationDeg, original.camera.elevationDeg);
}

TEST(Tune, ABudgetNothingMeetsOrABadOneIsOneLine) {
    const plab::test::CommandOutput none = plab::test::runPlab(
        fmt::format("tune {} --max-error 0 --size 16x16 --band 0", plab::test::presetPath("bench/spiky.json")));
    EXPECT_EQ(none.status, 1) << none.out;
    EXPECT_NE(none.out.find("spiky.json: no setting meets p99 <= 0 texels"), std::string::npos) << none.out;
    const plab::test::CommandOutput bad =
        plab::test::runPlab(fmt::format("tune {} --max-error -1", plab::test::presetPath("default.json")));
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_NE(bad.out.find("--max-error -1"), std::string::npos) << bad.out;
}

// The default budget is half a screen pixel (core/error_budget.h kDefaultPixelBudget); the two
// budgets exclude each other.
TEST(Tune, TheDefaultBudgetIsHalfAPixelAndOneBudgetAtATime) {
    const plab::test::CommandOutput px = plab::test::runPlab(
        fmt::format("tune {} --size 16x16 --band 0", plab::test::presetPath("bench/smooth.json")));
    EXPECT_EQ(px.status, 0) << px.out;
    EXPECT_NE(px.out.find("p99 px"), std::string::npos) << px.out;
    EXPECT_NE(px.out.find(" px (<= 0.5)"), std::string::npos) << px.out;
    const plab::test::CommandOutput both = plab::test::runPlab(fmt::format(
        "tune {} --max-error 0.5 --max-error-px 0.5", plab::test::presetPath("bench/smooth.json")));
    EXPECT_EQ(both.status, 2) << both.out;
    EXPECT_NE(both.out.find("give one budget, not both"), std::string::npos) << both.out;
}

}  // namespace
