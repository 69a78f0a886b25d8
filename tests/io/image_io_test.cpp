// Height maps and images from files through OpenImageIO: 8- and 16-bit PNG map to [0, 1] by
// OIIO's normalisation, EXR floats outside [0, 1] or non-finite are refused naming the file unless
// the preset asks for normalisation, the channel is chosen, writes are atomic, and the replay
// comparison counts what it should.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>
#include <array>
#include <utility>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "png_bytes.h"

namespace plab {
namespace {
namespace fs = std::filesystem;

fs::path dir() {
    const fs::path d = fs::path(PLAB_TEST_OUTPUT_DIR) / "image_io";
    fs::create_directories(d);
    return d;
}

// Writes a W x H image with `channels` channels of `type`, pixel (x, y, c) = f(x, y, c).
template <class F>
std::string writeFile(const std::string& name, int w, int h, int channels, OIIO::TypeDesc type, F f) {
    const std::string path = (dir() / name).string();
    std::vector<float> px(size_t(w) * h * channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c) px[(size_t(y) * w + x) * channels + c] = f(x, y, c);
    auto out = OIIO::ImageOutput::create(path);
    EXPECT_TRUE(out);
    OIIO::ImageSpec spec(w, h, channels, type);
    EXPECT_TRUE(out->open(path, spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
    return path;
}

HeightMapSource fileSource(const std::string& path, int channel = 0, bool normalize = false) {
    HeightMapSource s;
    s.file = path;
    s.channel = channel;
    s.normalize = normalize;
    return s;
}

TEST(ImageIo, EightBitPngMapsToUnitRangeRowZeroOnTop) {
    const std::string p = writeFile("ramp8.png", 4, 3, 1, OIIO::TypeDesc::UINT8,
                                    [](int x, int y, int) { return float(x * 60 + y * 10) / 255.0f; });
    const HeightMap m = loadHeightMap(fileSource(p));
    ASSERT_EQ(m.width(), 4);
    ASSERT_EQ(m.height(), 3);
    EXPECT_FLOAT_EQ(m.texel(3, 0, Wrap::Clamp), 180.0f / 255.0f);  // row 0 = the file's first row
    EXPECT_FLOAT_EQ(m.texel(0, 2, Wrap::Clamp), 20.0f / 255.0f);
}

TEST(ImageIo, SixteenBitPngKeepsItsPrecision) {
    const std::string p = writeFile("ramp16.png", 300, 1, 1, OIIO::TypeDesc::UINT16,
                                    [](int x, int, int) { return float(x) / 65535.0f; });
    const HeightMap m = loadHeightMap(fileSource(p));
    EXPECT_FLOAT_EQ(m.texel(1, 0, Wrap::Clamp), 1.0f / 65535.0f);  // finer than 8 bits
    EXPECT_FLOAT_EQ(m.texel(299, 0, Wrap::Clamp), 299.0f / 65535.0f);
}

TEST(ImageIo, ChannelIsChosen) {
    const std::string p = writeFile("rgba.png", 2, 2, 4, OIIO::TypeDesc::UINT8,
                                    [](int, int, int c) { return float(c) / 3.0f; });
    EXPECT_NEAR(loadHeightMap(fileSource(p, 2)).texel(0, 0, Wrap::Clamp), 2.0f / 3.0f, 1.0f / 255.0f);
    try {
        loadHeightMap(fileSource(p, 4));
        FAIL() << "channel 4 of 4 accepted";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
}

TEST(ImageIo, ExrOutsideUnitRangeIsRefusedUnlessNormalised) {
    const std::string p = writeFile("wide.exr", 3, 1, 1, OIIO::TypeDesc::FLOAT,
                                    [](int x, int, int) { return -1.0f + 2.0f * float(x); });  // -1, 1, 3
    try {
        loadHeightMap(fileSource(p));
        FAIL() << "out-of-range EXR accepted";
    } catch (const ImageError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(p), std::string::npos) << msg;
        EXPECT_NE(msg.find("normalize"), std::string::npos) << msg;
    }
    const HeightMap m = loadHeightMap(fileSource(p, 0, true));
    EXPECT_FLOAT_EQ(m.texel(0, 0, Wrap::Clamp), 0.0f);
    EXPECT_FLOAT_EQ(m.texel(1, 0, Wrap::Clamp), 0.5f);
    EXPECT_FLOAT_EQ(m.texel(2, 0, Wrap::Clamp), 1.0f);
}

TEST(ImageIo, InvertTurnsADepthMapIntoHeightsAfterNormalising) {
    const std::string p = writeFile("depth8.png", 3, 1, 1, OIIO::TypeDesc::UINT8,
                                    [](int x, int, int) { return float(x * 100) / 255.0f; });
    HeightMapSource s = fileSource(p);
    s.invert = true;
    const HeightMap m = loadHeightMap(s);
    EXPECT_FLOAT_EQ(m.texel(0, 0, Wrap::Clamp), 1.0f);
    EXPECT_FLOAT_EQ(m.texel(2, 0, Wrap::Clamp), 1.0f - 200.0f / 255.0f);
    // Normalised first, then inverted: -1, 1, 3 -> 0, 0.5, 1 -> 1, 0.5, 0.
    const std::string wide = writeFile("wide-depth.exr", 3, 1, 1, OIIO::TypeDesc::FLOAT,
                                       [](int x, int, int) { return -1.0f + 2.0f * float(x); });
    HeightMapSource w = fileSource(wide, 0, true);
    w.invert = true;
    const HeightMap n = loadHeightMap(w);
    EXPECT_FLOAT_EQ(n.texel(0, 0, Wrap::Clamp), 1.0f);
    EXPECT_FLOAT_EQ(n.texel(1, 0, Wrap::Clamp), 0.5f);
    EXPECT_FLOAT_EQ(n.texel(2, 0, Wrap::Clamp), 0.0f);
    // A generated map too.
    HeightMapSource g;
    g.generator.name = "noise";
    g.generator.width = g.generator.height = 8;
    const HeightMap plain = loadHeightMap(g);
    g.invert = true;
    const HeightMap flipped = loadHeightMap(g);
    EXPECT_FLOAT_EQ(flipped.texel(3, 5, Wrap::Clamp), 1.0f - plain.texel(3, 5, Wrap::Clamp));
}

TEST(ImageIo, AlbedoFilesAreDecodedFromSrgbWhateverTheirBitDepth) {
    // 8-bit 128 and 16-bit 0.5: sRGB 0.5 is linear 0.2140; 0 and 1 stay; 0.04 is on the linear toe.
    for (const auto& [name, type] : {std::pair{"albedo8.png", OIIO::TypeDesc::UINT8}, {"albedo16.png", OIIO::TypeDesc::UINT16}}) {
        const std::string p = writeFile(name, 4, 1, 3, type, [](int x, int, int) {
            return std::array<float, 4>{0.0f, 0.5f, 1.0f, 0.04f}[size_t(x)];
        });
        AlbedoSource a;
        a.file = p;
        const Image rgb = loadAlbedo(a, HeightMap());
        const double q = type == OIIO::TypeDesc::UINT8 ? 1.0 / 255.0 : 1.0 / 65535.0;  // the file's rounding
        EXPECT_NEAR(rgb.at(0, 0, 0), 0.0, 1e-7) << name;
        EXPECT_NEAR(rgb.at(1, 0, 1), 0.21404, 0.0045 * q * 255.0 + 1e-4) << name;
        EXPECT_NEAR(rgb.at(2, 0, 2), 1.0, 1e-6) << name;
        EXPECT_NEAR(rgb.at(3, 0, 0), 0.04 / 12.92, q) << name;
    }
}

TEST(ImageIo, NonFiniteExrIsRefusedEvenWhenNormalised) {
    const std::string p = writeFile("nan.exr", 2, 1, 1, OIIO::TypeDesc::FLOAT,
                                    [](int x, int, int) { return x ? NAN : 0.5f; });
    EXPECT_THROW(loadHeightMap(fileSource(p, 0, true)), ImageError);
}

TEST(ImageIo, UnreadableFileNamesIt) {
    const std::string p = (dir() / "not-an-image.png").string();
    std::ofstream(p) << "plain text";
    try {
        readImage(p);
        FAIL();
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
}

TEST(ImageIo, PngWriteIsAtomicAndRoundTrips) {
    Image img(5, 4, 3);
    for (size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 7) / 6.0f;
    const std::string p = (dir() / "out.png").string();
    writePng8(img, p);
    const Image back = readImage(p);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.channels, 3);
    for (size_t k = 0; k < img.pixels.size(); ++k) EXPECT_NEAR(back.pixels[k], img.pixels[k], 0.5f / 255.0f + 1e-6f);
    // No temporary left beside it.
    for (const auto& e : fs::directory_iterator(dir())) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
    // A write into a missing, uncreatable place throws and leaves the old file alone.
    EXPECT_THROW(writePng8(img, "/proc/plab-cannot-write/x.png"), WriteError);
    EXPECT_TRUE(fs::exists(p));
}

using plab::test::pngBytes;

std::string errorOfRead(const std::string& path) {
    try {
        readImage(path);
    } catch (const ImageError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no ImageError for " << path;
    return "";
}

TEST(ImageIo, AHeaderClaimingHugeDimensionsIsRefusedBeforeAllocating) {
    // 100000 x 100000 in the header, a few bytes of data: refused from the header alone (it was a
    // std::bad_alloc after trying to allocate 40 GB).
    const std::string p = (dir() / "bomb.png").string();
    std::ofstream(p, std::ios::binary) << pngBytes(100000, 100000, std::string(16, '\0'));
    EXPECT_EQ(errorOfRead(p), p + ": 100000 x 100000 pixels; plab reads images up to 16384 pixels a side and "
                                  "16777216 pixels in all");
    // One past the pixel budget with both sides allowed is refused too.
    std::ofstream(p, std::ios::binary) << pngBytes(16384, 1025, std::string(16, '\0'));
    EXPECT_NE(errorOfRead(p).find("16384 x 1025 pixels"), std::string::npos);
}

TEST(ImageIo, ACorruptImageIsOneLineAndNothingElseIsPrinted) {
    const std::string p = (dir() / "corrupt.png").string();
    std::ofstream(p, std::ios::binary) << pngBytes(4, 4, "garbage, not zlib");
    testing::internal::CaptureStderr();
    const std::string message = errorOfRead(p);
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "");  // libpng printed "libpng error: IDAT: incorrect header check" on its own
    EXPECT_EQ(message.rfind(p + ": cannot decode image: ", 0), 0u) << message;
    EXPECT_NE(message.find("incorrect header check"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(ImageIo, CompareCountsFailingPixels) {
    Image a(10, 10, 3), b(10, 10, 3);
    b.at(3, 4, 1) = 0.5f;   // one pixel far off
    b.at(7, 7, 0) = 0.01f;  // one pixel within the threshold
    const ImageComparison c = compareImages(a, b, 0.02);
    EXPECT_EQ(c.failCount, 1);
    EXPECT_DOUBLE_EQ(c.failFraction, 0.01);
    EXPECT_NEAR(c.maxError, 0.5, 1e-6);
    EXPECT_FALSE(c.sizeMismatch);
    EXPECT_TRUE(compareImages(a, Image(9, 10, 3), 0.02).sizeMismatch);
    const Image d = diffImage(a, b, 1.0f);
    EXPECT_NEAR(d.at(3, 4, 1), 0.5f, 1e-6f);
    EXPECT_EQ(d.at(0, 0, 0), 0.0f);
}

}  // namespace
}  // namespace plab
