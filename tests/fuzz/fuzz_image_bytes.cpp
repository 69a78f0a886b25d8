// Bytes -> a file in the scratch directory -> plab::loadHeightMap or plab::loadAlbedo (both via
// plab::readImage). plab's reader takes a path, not an OIIO IOProxy, so the bytes go through a
// real file. Its extension follows the magic number (PNG, EXR, TIFF, JPEG, BMP, WebP, else TGA, which has
// none); OIIO falls back to trying every reader when the extension's one refuses the file.
// ImageError is the documented refusal; anything else escaping, or a sanitizer report, is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <OpenImageIO/imageio.h>

#include "fuzz_common.h"
#include "io/image_io.h"

namespace {

const char* extensionFor(std::string_view b) {
    auto starts = [&](std::string_view magic) { return b.substr(0, magic.size()) == magic; };
    if (starts("\x89PNG")) return ".png";
    if (starts(std::string_view("\x76\x2f\x31\x01", 4))) return ".exr";
    if (starts("II*") || starts(std::string_view("MM\0*", 4))) return ".tif";
    if (starts("\xff\xd8")) return ".jpg";
    if (starts("BM")) return ".bmp";  // texture_set.cpp accepts BMP and WebP too
    if (starts("RIFF") && b.size() >= 12 && b.substr(8, 4) == "WEBP") return ".webp";
    return ".tga";
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Deterministic, and one core is all a fuzz run gets. OpenEXR keeps a line buffer per pool
    // thread, allocated at open from the header's width before plab can refuse it.
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", -1);  // -1: no OpenEXR pool, one line buffer
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const std::string path = (plab::fuzz::scratch() / (std::string("input") + extensionFor(bytes))).string();
    plab::fuzz::writeFile(path, bytes);
    // The last byte picks the reader: bit 1 the albedo (which takes what the height map refuses:
    // floats outside [0, 1], any channel count), else the height map, normalising when bit 0 is set.
    // One read per input, as OIIO's open dominates and some headers are slow under ASan (README).
    const uint8_t last = size > 0 ? data[size - 1] : 0;
    try {
        if (last & 2) {
            plab::AlbedoSource albedo;
            albedo.file = path;
            (void)plab::loadAlbedo(albedo, plab::HeightMap());
        } else {
            plab::HeightMapSource height;
            height.file = path;
            height.normalize = last & 1;
            (void)plab::loadHeightMap(height);
        }
    } catch (const plab::ImageError&) {
    }
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return 0;
}
