// Replay and bench the way CI servers read them: `replay --junit` (JUnit XML, one test case per
// preset, a failure naming its pixel count and diff image), `--shard I/N` (every preset in exactly
// one shard, and adding a preset moves no other), and `bench --merge` (a 3-way sharded quick sweep,
// merged, has the unsharded run's errors and fetch counts bit for bit; files of another size are
// refused naming the file and the difference).
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "run_command.h"
#include "test_paths.h"

namespace {
namespace fs = std::filesystem;
using plab::test::CommandOutput;

CommandOutput run(const std::string& args) { return plab::test::runPlab(args); }
fs::path scratch(const std::string& name) { return plab::test::scratchDir("cli", name); }
std::string presetsDir() { return std::string(PLAB_SOURCE_DIR) + "/presets"; }

TEST(CiFormats, JunitHasOneCasePerPresetAndAFailureNamingPixelsAndTheDiffImage) {
    const fs::path dir = scratch("junit");
    std::string text = plab::test::readFile(presetsDir() + "/default.json");
    const std::string from = "\"height_scale\": 0.06", ref = "\"reference\": \"default.png\"";
    ASSERT_NE(text.find(from), std::string::npos);
    ASSERT_NE(text.find(ref), std::string::npos);
    text.replace(text.find(from), from.size(), "\"height_scale\": 0.12");
    text.replace(text.find(ref), ref.size(), "\"reference\": \"" + presetsDir() + "/default.png\"");
    std::ofstream(dir / "perturbed.json") << text;
    const fs::path xml = dir / "replay.xml";
    const CommandOutput r = run("replay " + presetsDir() + "/default.json " + (dir / "perturbed.json").string() +
                                " --out " + (dir / "out").string() + " --junit " + xml.string());
    EXPECT_EQ(r.status, 1) << r.out;
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file(xml.c_str())) << xml;
    const pugi::xml_node suite = doc.child("testsuites").child("testsuite");
    ASSERT_TRUE(suite) << r.out;
    EXPECT_EQ(suite.attribute("tests").as_int(), 2);
    EXPECT_EQ(suite.attribute("failures").as_int(), 1);
    std::map<std::string, pugi::xml_node> cases;
    for (pugi::xml_node c : suite.children("testcase")) cases[c.attribute("name").value()] = c;
    ASSERT_EQ(cases.size(), 2u);
    EXPECT_FALSE(cases["default"].child("failure")) << "default matches its reference";
    const pugi::xml_node failure = cases["perturbed"].child("failure");
    ASSERT_TRUE(failure);
    const std::string message = failure.attribute("message").value();
    EXPECT_TRUE(std::regex_search(message, std::regex(R"(: [1-9]\d* pixels differ)"))) << message;
    EXPECT_NE(message.find((dir / "out" / "perturbed.diff.png").string()), std::string::npos) << message;
    EXPECT_TRUE(fs::exists(dir / "out" / "perturbed.diff.png"));
}

// The presets a `replay --shard I/N` run replays (its "ok"/"FAIL" lines).
std::set<std::string> replayed(const std::string& out) {
    std::set<std::string> names;
    static const std::regex line(R"((?:^|\n)(?:ok  |FAIL) (\S+))");
    for (std::sregex_iterator it(out.begin(), out.end(), line), end; it != end; ++it) names.insert((*it)[1]);
    return names;
}

TEST(CiFormats, EveryPresetIsInExactlyOneShardAndAddingOneMovesNoOther) {
    std::vector<std::string> presets;
    for (const auto& e : fs::directory_iterator(presetsDir()))
        if (e.path().extension() == ".json") presets.push_back(e.path().string());
    std::sort(presets.begin(), presets.end());
    std::string list;
    for (const auto& p : presets) list += " " + p;
    const auto shardsOf = [&](const std::string& args) {
        std::vector<std::set<std::string>> shards;
        for (int i = 1; i <= 3; ++i) {
            const CommandOutput r = run("replay" + args + " --shard " + std::to_string(i) + "/3");
            EXPECT_EQ(r.status, 0) << r.out;
            shards.push_back(replayed(r.out));
        }
        return shards;
    };
    const auto shards = shardsOf(list);
    std::multiset<std::string> all;
    for (const auto& s : shards) all.insert(s.begin(), s.end());
    EXPECT_EQ(all.size(), presets.size()) << "each preset in exactly one shard";
    EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), presets.size());
    // One more preset (a copy under another name): every other stays where it was.
    const fs::path extra = scratch("shard") / "another.json";
    std::string copy = plab::test::readFile(presetsDir() + "/default.json");
    const std::string ref = "\"reference\": \"default.png\"";
    ASSERT_NE(copy.find(ref), std::string::npos);
    copy.replace(copy.find(ref), ref.size(), "\"reference\": \"" + presetsDir() + "/default.png\"");
    std::ofstream(extra) << copy;
    const auto more = shardsOf(list + " " + extra.string());
    for (int i = 0; i < 3; ++i) {
        std::set<std::string> without = more[size_t(i)];
        without.erase("another");
        EXPECT_EQ(without, shards[size_t(i)]) << "shard " << i + 1;
    }
    const CommandOutput bad = run("replay --shard 4/3");
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_NE(bad.out.find("--shard 4/3: I must be in [1, N]"), std::string::npos) << bad.out;
}

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

std::string keyOf(const nlohmann::json& run) {
    return run["preset"].get<std::string>() + "|" + run["technique"].get<std::string>() + "|" + run["setting"].dump() +
           "|" + run["elevation_deg"].dump();
}

TEST(CiFormats, AShardedQuickSweepMergedHasTheUnshardedErrorsAndFetchesBitForBit) {
    const fs::path dir = scratch("merge");
    const std::string bench = presetsDir() + "/bench/";
    const std::string presets = " " + bench + "smooth.json " + bench + "spiky.json " + bench + "discontinuous.json";
    const CommandOutput whole = run("bench --quick" + presets + " --json " + (dir / "whole.json").string());
    ASSERT_EQ(whole.status, 0) << whole.out;
    std::string merge;
    for (int i = 1; i <= 3; ++i) {
        const fs::path out = dir / ("shard" + std::to_string(i) + ".json");
        const CommandOutput r = run("bench --quick" + presets + " --shard " + std::to_string(i) + "/3 --json " + out.string());
        ASSERT_EQ(r.status, 0) << r.out;
        merge.append(" ").append(out.string());
    }
    const CommandOutput m = run("bench --merge" + merge + " --json " + (dir / "merged.json").string() + " --plot " +
                                (dir / "merged.png").string());
    ASSERT_EQ(m.status, 0) << m.out;
    const nlohmann::json a = readJson(dir / "whole.json"), b = readJson(dir / "merged.json");
    std::map<std::string, nlohmann::json> byKey;
    for (const auto& run : a["runs"]) byKey[keyOf(run)] = run;
    ASSERT_EQ(b["runs"].size(), a["runs"].size());
    for (const auto& run : b["runs"]) {
        const auto it = byKey.find(keyOf(run));
        ASSERT_NE(it, byKey.end()) << keyOf(run);
        for (const char* k : {"error_texels", "error_px", "fetches_per_pixel", "iterations_per_pixel", "pixels",
                              "overshoot_fraction", "swim"})
            EXPECT_EQ(run[k], it->second[k]) << keyOf(run) << " " << k;
    }
    // Which machine measured which presets: every preset named once over the shards.
    std::multiset<std::string> named;
    for (const auto& s : b["machine"]["shards"])
        for (const auto& p : s["presets"]) named.insert(p.get<std::string>());
    EXPECT_EQ(named, (std::multiset<std::string>{"discontinuous", "smooth", "spiky"}));
    EXPECT_EQ(b["settings"], a["settings"]);

    // Only the whole set merges: a shard twice, or one missing, is refused.
    const std::string first = (dir / "shard1.json").string();
    const CommandOutput twice = run("bench --merge" + merge + " " + first + " --json " + (dir / "x.json").string());
    EXPECT_EQ(twice.status, 2) << twice.out;
    EXPECT_NE(twice.out.find("--merge " + first + ": shard 1/3 is also " + first), std::string::npos) << twice.out;
    const CommandOutput missing = run("bench --merge " + first + " " + (dir / "shard2.json").string() + " --json " +
                                      (dir / "x.json").string());
    EXPECT_EQ(missing.status, 2) << missing.out;
    EXPECT_NE(missing.out.find("--merge: shard 3/3 is missing"), std::string::npos) << missing.out;

    // Another resolution: refused, naming the file and what differs.
    const fs::path other = dir / "other.json";
    ASSERT_EQ(run("bench --quick --size 32x32 " + bench + "smooth.json --json " + other.string()).status, 0);
    const CommandOutput bad = run("bench --merge" + merge + " " + other.string() + " --json " + (dir / "x.json").string());
    EXPECT_EQ(bad.status, 2) << bad.out;
    EXPECT_NE(bad.out.find("--merge " + other.string() + ": resolution [32,32] differs"), std::string::npos) << bad.out;
}

}  // namespace
