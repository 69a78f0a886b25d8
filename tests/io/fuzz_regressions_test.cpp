// Reproducers the libFuzzer targets found (tests/fuzz/regressions/<target>/, tests/fuzz/README.md),
// replayed through the same calls as the targets: every one must end in plab's documented error
// (ImageError, PresetError) or a value, never another exception or a crash.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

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

std::vector<fs::path> inputsOf(const std::string& target) {
    std::vector<fs::path> inputs;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(regressions(target), ec)) inputs.push_back(entry.path());
    return inputs;
}

std::string bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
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
        EXPECT_NE(std::string(e.what()).find("leak-oiio-png-truncated-idat.png"), std::string::npos) << e.what();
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
        EXPECT_NE(what.find("oom-openexr-string-attribute-1.7gb.exr: cannot read image: corrupt EXR: header attribute"),
                  std::string::npos) << what;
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
    for (const char* target : {"fuzz_preset_text", "fuzz_preset_roundtrip"})
        for (const fs::path& input : inputsOf(target)) {
            SCOPED_TRACE(std::string(target) + "/" + input.filename().string());
            Preset preset;
            try {
                preset = parsePreset(bytesOf(input), "fuzz.json", /*checkFiles=*/false);
            } catch (const PresetError&) {
                continue;
            }
            const std::string once = presetToJson(preset, "fuzz.json");
            EXPECT_EQ(presetToJson(parsePreset(once, "fuzz.json", false), "fuzz.json"), once);
        }
}

}  // namespace
}  // namespace plab::test
