// OpenImageIO <-> core images: reading (normalised to float), atomic PNG writes, height maps and
// albedo from presets, and the per-pixel comparison replay uses.
#include "io/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "core/generators.h"

namespace plab {
namespace fs = std::filesystem;
using namespace OIIO;

Image readImage(const std::string& path) {
    auto in = ImageInput::open(path);
    if (!in) throw ImageError(fmt::format("{}: cannot read image: {}", path, OIIO::geterror()));
    const ImageSpec& spec = in->spec();
    Image image(spec.width, spec.height, spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, image.pixels.data()))
        throw ImageError(fmt::format("{}: cannot decode image: {}", path, in->geterror()));
    return image;
}

static void writeAtomically(const std::string& path, const std::function<bool(const std::string&)>& write) {
    const fs::path target(path);
    if (target.has_parent_path()) {
        std::error_code ec;
        fs::create_directories(target.parent_path(), ec);
    }
    // Keep the extension so OpenImageIO picks the format from the temporary name.
    const fs::path tmp = target.parent_path() / fmt::format(".{}.tmp-{}{}", target.stem().string(),
                                                           ::getpid(), target.extension().string());
    if (!write(tmp.string())) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw ImageError(fmt::format("{}: cannot write image: {}", path, OIIO::geterror()));
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw ImageError(fmt::format("{}: cannot write image: {}", path, ec.message()));
    }
}

void writePng8(const Image& image, const std::string& path) {
    writeAtomically(path, [&](const std::string& tmp) {
        ImageSpec spec(image.width, image.height, image.channels, TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        std::vector<float> clamped(image.pixels.size());
        std::transform(image.pixels.begin(), image.pixels.end(), clamped.begin(),
                       [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; });
        auto out = ImageOutput::create(tmp);
        if (!out || !out->open(tmp, spec)) return false;
        const bool ok = out->write_image(TypeDesc::FLOAT, clamped.data());
        return out->close() && ok;
    });
}

void writeImage(const Image& image, const std::string& path) {
    writeAtomically(path, [&](const std::string& tmp) {
        ImageSpec spec(image.width, image.height, image.channels, TypeDesc::FLOAT);
        auto out = ImageOutput::create(tmp);
        if (!out || !out->open(tmp, spec)) return false;
        const bool ok = out->write_image(TypeDesc::FLOAT, image.pixels.data());
        return out->close() && ok;
    });
}

HeightMap loadHeightMap(const HeightMapSource& source) {
    if (!source.file) {
        try {
            return generateHeightMap(source.generator);
        } catch (const std::invalid_argument& e) {
            throw ImageError(e.what());
        }
    }
    const std::string& path = *source.file;
    const Image image = readImage(path);
    if (source.channel < 0 || source.channel >= image.channels)
        throw ImageError(fmt::format("{}: channel {} requested but the image has {}", path, source.channel,
                                     image.channels));
    std::vector<float> texels(size_t(image.width) * image.height);
    float lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const float v = image.at(x, y, source.channel);
            if (!std::isfinite(v))
                throw ImageError(fmt::format("{}: non-finite height at texel ({}, {})", path, x, y));
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            texels[size_t(y) * image.width + x] = v;
        }
    if (lo < 0.0f || hi > 1.0f) {
        if (!source.normalize)
            throw ImageError(fmt::format("{}: heights span [{}, {}], outside [0, 1]; set \"normalize\": true "
                                         "in the preset's height_map to rescale them",
                                         path, lo, hi));
        const float range = hi - lo;
        for (float& v : texels) v = range > 0.0f ? (v - lo) / range : 0.0f;
    }
    return HeightMap(image.width, image.height, std::move(texels));
}

Image loadAlbedo(const AlbedoSource& source, const HeightMap& heightMap) {
    if (source.file) {
        Image image = readImage(*source.file);
        Image rgb(image.width, image.height, 3);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = image.at(x, y, std::min(c, image.channels - 1));
        return rgb;
    }
    if (source.generator == "constant") {
        Image rgb(1, 1, 3);
        for (int c = 0; c < 3; ++c) rgb.at(0, 0, c) = source.color[c];
        return rgb;
    }
    return deriveAlbedo(heightMap);
}

static ImageBuf wrap(const Image& image) {
    // ImageBuf over the caller's pixels (read-only use: compare and absdiff do not write to it).
    ImageSpec spec(image.width, image.height, image.channels, TypeDesc::FLOAT);
    return ImageBuf(spec, const_cast<float*>(image.pixels.data()));
}

ImageComparison compareImages(const Image& actual, const Image& reference, double failThreshold) {
    ImageComparison result;
    if (actual.width != reference.width || actual.height != reference.height ||
        actual.channels != reference.channels) {
        result.sizeMismatch = true;
        result.maxError = 1.0;
        result.failCount = int64_t(actual.width) * actual.height;
        result.failFraction = 1.0;
        return result;
    }
    // OIIO counts a pixel as failing when any channel differs by more than failthresh.
    const auto r = ImageBufAlgo::compare(wrap(actual), wrap(reference), float(failThreshold),
                                         float(failThreshold));
    const double pixels = double(actual.width) * actual.height;
    result.meanError = r.meanerror;
    result.maxError = r.maxerror;
    result.failCount = int64_t(r.nfail);
    result.failFraction = pixels > 0 ? double(r.nfail) / pixels : 0.0;
    return result;
}

Image diffImage(const Image& actual, const Image& reference, float gain) {
    const int w = std::max(actual.width, reference.width), h = std::max(actual.height, reference.height);
    Image diff(w, h, 3);
    if (actual.width != reference.width || actual.height != reference.height ||
        actual.channels != reference.channels) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) diff.at(x, y, 0) = 1.0f;  // sizes differ: all red
        return diff;
    }
    ImageBuf absdiff = ImageBufAlgo::absdiff(wrap(actual), wrap(reference));
    ImageBuf scaled = ImageBufAlgo::mul(absdiff, gain);
    ImageBuf rgb = ImageBufAlgo::channels(scaled, 3, {0, std::min(1, actual.channels - 1), std::min(2, actual.channels - 1)});
    ImageBuf clamped = ImageBufAlgo::clamp(rgb, 0.0f, 1.0f);
    clamped.get_pixels(ROI::All(), TypeDesc::FLOAT, diff.pixels.data());
    return diff;
}

}  // namespace plab
