// Writes the tiny image seeds of corpus/fuzz_image_bytes (a few hundred bytes each): the formats
// a height map or albedo may come in, 8/16-bit and float, 1-4 channels, one float map outside
// [0, 1] (the normalize path) and one with a NaN. Not part of any build; run once by hand:
//   c++ -std=c++17 tests/fuzz/make_image_seeds.cpp $(pkg-config --cflags --libs OpenImageIO) \
//       -o /tmp/make_image_seeds && /tmp/make_image_seeds tests/fuzz/corpus/fuzz_image_bytes
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

static bool write(const std::string& path, int w, int h, int c, OIIO::TypeDesc type, float scale, float offset,
                  bool nan = false) {
    std::vector<float> px(size_t(w) * h * c);
    for (size_t i = 0; i < px.size(); ++i) px[i] = offset + scale * float((i * 7) % 11) / 10.0f;
    if (nan) px[1] = NAN;
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(w, h, c, type);
    if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data()) || !out->close()) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), OIIO::geterror().c_str());
        return false;
    }
    return true;
}

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    const std::string d = std::string(argv[1]) + "/";
    using OIIO::TypeDesc;
    bool ok = true;
    ok &= write(d + "gray8.png", 8, 8, 1, TypeDesc::UINT8, 1, 0);
    ok &= write(d + "rgba16.png", 4, 4, 4, TypeDesc::UINT16, 1, 0);
    ok &= write(d + "rgb_half.exr", 4, 4, 3, TypeDesc::HALF, 1, 0);
    ok &= write(d + "gray_float_out_of_range.exr", 4, 4, 1, TypeDesc::FLOAT, 4, -1);
    ok &= write(d + "gray_float_nan.exr", 2, 2, 1, TypeDesc::FLOAT, 1, 0, true);
    ok &= write(d + "rgb8.tif", 4, 4, 3, TypeDesc::UINT8, 1, 0);
    ok &= write(d + "gray_float.tif", 4, 4, 1, TypeDesc::FLOAT, 1, 0);
    ok &= write(d + "rgb8.jpg", 8, 8, 3, TypeDesc::UINT8, 1, 0);
    ok &= write(d + "rgba8.tga", 4, 4, 4, TypeDesc::UINT8, 1, 0);
    ok &= write(d + "rgb8.bmp", 4, 4, 3, TypeDesc::UINT8, 1, 0);
    ok &= write(d + "rgba8.webp", 4, 4, 4, TypeDesc::UINT8, 1, 0);
    return ok ? 0 : 1;
}
