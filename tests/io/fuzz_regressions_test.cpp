// Reproducers the libFuzzer targets found (tests/fuzz/regressions/<target>/, tests/fuzz/README.md),
// replayed through the same calls as the targets: every one must end in plab's documented error
// (ImageError, PresetError) or a value, never another exception or a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/image_io.h"
#include "io/preset_io.h"

#if defined(__SANITIZE_ADDRESS__)
#define PLAB_TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PLAB_TEST_LSAN 1
#endif
#endif
#ifdef PLAB_TEST_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace plab::test {
namespace {
namespace fs = std::filesystem;

// OpenImageIO 2.4.7 leaks its error string on a truncated PNG (libpng longjmps past it; see
// tests/fuzz/lsan.supp): not plab's, so the sanitizer build does not count what is allocated
// while an image regression is read.
struct ThirdPartyLeaksIgnored {
#ifdef PLAB_TEST_LSAN
    __lsan::ScopedDisabler disabler;
#endif
};

fs::path regressions(const std::string& target) {
    return fs::path(PLAB_SOURCE_DIR) / "tests/fuzz/regressions" / target;
}

std::string bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The regression inputs of a target, sorted. A missing or empty folder is a failure of the caller's
// test: a replay over zero inputs would pass for the wrong reason.
std::vector<fs::path> inputsOf(const std::string& target) {
    std::vector<fs::path> inputs;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(regressions(target), ec)) inputs.push_back(entry.path());
    if (ec) ADD_FAILURE() << regressions(target) << ": " << ec.message();
    std::sort(inputs.begin(), inputs.end());
    return inputs;
}

// The fuzz targets: one corpus folder each (tests/fuzz/corpus/<target>, what scripts/fuzz seeds
// them with), at least four.
std::vector<std::string> fuzzTargets() {
    std::vector<std::string> targets;
    for (const auto& entry : fs::directory_iterator(fs::path(PLAB_SOURCE_DIR) / "tests/fuzz/corpus"))
        if (entry.is_directory()) targets.push_back(entry.path().filename().string());
    std::sort(targets.begin(), targets.end());
    return targets;
}

TEST(FuzzRegressions, EveryTargetHasRegressionInputs) {
    const std::vector<std::string> targets = fuzzTargets();
    EXPECT_GE(targets.size(), 4u);
    for (const std::string& target : targets) EXPECT_FALSE(inputsOf(target).empty()) << target;
}

// The preset targets' folders hold at least the deep-nesting and duplicate-key inputs, and those are
// refused with the reader's own messages.
TEST(FuzzRegressions, DeepNestingAndDuplicateKeysAreRefusedWithTheirMessages) {
    struct Expected {
        const char* target;
        const char* file;
        const char* message;
    };
    for (const Expected& e :
         {Expected{"fuzz_preset_text", "deep-nesting-5000.json", "nested more than 32 levels deep"},
          Expected{"fuzz_preset_text", "duplicate-key-nested.json",
                   "/technique/name: duplicate key (each key may appear once)"},
          Expected{"fuzz_preset_text", "duplicate-key-top.json",
                   "/plab_preset: duplicate key (each key may appear once)"},
          Expected{"fuzz_preset_roundtrip", "deep-nesting-in-technique.json",
                   "nested more than 32 levels deep"},
          Expected{"fuzz_preset_roundtrip", "duplicate-key-camera.json",
                   "/camera/fov_deg: duplicate key (each key may appear once)"}}) {
        SCOPED_TRACE(std::string(e.target) + "/" + e.file);
        const fs::path input = regressions(e.target) / e.file;
        ASSERT_TRUE(fs::is_regular_file(input));
        try {
            parsePreset(bytesOf(input), "fuzz.json", /*checkFiles=*/false);
            ADD_FAILURE() << "read";
        } catch (const PresetError& error) {
            EXPECT_NE(std::string(error.what()).find(e.message), std::string::npos) << error.what();
        }
    }
}


// A PNG cut short inside IDAT: refused, naming the file.
TEST(FuzzRegressions, TruncatedPngIsAnImageError) {
    HeightMapSource source;
    source.file = (regressions("fuzz_image_bytes") / "leak-oiio-png-truncated-idat.png").string();
    [[maybe_unused]] const ThirdPartyLeaksIgnored ignored;
    try {
        loadHeightMap(source);
        FAIL() << "a truncated PNG was read";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("leak-oiio-png-truncated-idat.png"), std::string::npos)
            << e.what();
    }
}

// An EXR of 403 bytes whose header claims a 1.7 GB string attribute: OpenEXR would allocate it
// before reading; plab refuses the header first, naming the attribute.
TEST(FuzzRegressions, ExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrAllocatesIt) {
    HeightMapSource source;
    source.file = (regressions("fuzz_image_bytes") / "oom-openexr-string-attribute-1.7gb.exr").string();
    try {
        loadHeightMap(source);
        FAIL() << "the EXR was read";
    } catch (const ImageError& e) {
        const std::string what = e.what();
        EXPECT_NE(
            what.find(
                "oom-openexr-string-attribute-1.7gb.exr: cannot read image: corrupt EXR: header attribute"),
            std::string::npos)
            << what;
        EXPECT_NE(what.find("more than the file's 403"), std::string::npos) << what;
    }
}

TEST(FuzzRegressions, ImageInputsEndInImageErrorOrAMap) {
    [[maybe_unused]] const ThirdPartyLeaksIgnored ignored;
    for (const fs::path& input : inputsOf("fuzz_image_bytes")) {
        SCOPED_TRACE(input.filename().string());
        HeightMapSource height;
        height.file = input.string();
        try {
            loadHeightMap(height);
        } catch (const ImageError&) {
        }
        AlbedoSource albedo;
        albedo.file = input.string();
        try {
            loadAlbedo(albedo, HeightMap());
        } catch (const ImageError&) {
        }
    }
}

TEST(FuzzRegressions, PresetInputsEndInPresetErrorOrAStableRoundTrip) {
    int replayed = 0, read = 0;
    for (const char* target : {"fuzz_preset_text", "fuzz_preset_roundtrip"})
        for (const fs::path& input : inputsOf(target)) {
            ++replayed;
            SCOPED_TRACE(std::string(target) + "/" + input.filename().string());
            Preset preset;
            try {
                preset = parsePreset(bytesOf(input), "fuzz.json", /*checkFiles=*/false);
            } catch (const PresetError&) {
                continue;
            }
            ++read;
            const std::string once = presetToJson(preset, "fuzz.json");
            EXPECT_EQ(presetToJson(parsePreset(once, "fuzz.json", false), "fuzz.json"), once);
        }
    EXPECT_GE(replayed, 6);
    EXPECT_GE(read, 1) << "at least one input reads and is round-tripped";
}

}  // namespace
}  // namespace plab::test
