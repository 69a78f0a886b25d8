// OpenImageIO <-> core images: reading (normalised to float), atomic PNG writes, height maps and
// albedo from presets, and the per-pixel comparison replay uses.
#include "io/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <mutex>
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "core/generators.h"
#include "core/normal_map.h"
#include "io/atomic_file.h"

namespace plab {
namespace fs = std::filesystem;
using namespace OIIO;

namespace {

// OpenImageIO's format plugins (libpng's default error handler among them) print to stderr on
// their own, and OIIO prints errors nobody retrieved when a reader closes. plab speaks in one line
// per problem, so while a codec runs, file descriptor 2 points at a scratch file; whatever landed
// there is folded into plab's own message (or dropped when the call succeeded). Process-wide, so
// captures are serialised; another thread's stderr output in that window is kept, not lost.
class StderrCapture {
public:
    StderrCapture() : mLock(sMutex) {
        std::fflush(stderr);
        mScratch = std::tmpfile();
        mSaved = ::dup(2);
        if (mScratch && mSaved >= 0) ::dup2(::fileno(mScratch), 2);
    }
    ~StderrCapture() { release(); }
    StderrCapture(const StderrCapture&) = delete;
    StderrCapture& operator=(const StderrCapture&) = delete;

    // Restores stderr and returns what was written meanwhile, as one line.
    std::string release() {
        if (mSaved < 0) return {};
        std::fflush(stderr);
        ::dup2(mSaved, 2);
        ::close(mSaved);
        mSaved = -1;
        std::string text;
        if (mScratch) {
            std::rewind(mScratch);
            char buf[512];
            size_t n;
            while ((n = std::fread(buf, 1, sizeof buf, mScratch)) > 0 && text.size() < 4096) text.append(buf, n);
            std::fclose(mScratch);
            mScratch = nullptr;
        }
        return oneLine(text);
    }
    static std::string oneLine(std::string s) {
        for (char& c : s)
            if (c == '\n' || c == '\r') c = ' ';
        while (!s.empty() && s.back() == ' ') s.pop_back();
        return s;
    }

private:
    static inline std::mutex sMutex;
    std::lock_guard<std::mutex> mLock;
    std::FILE* mScratch = nullptr;
    int mSaved = -1;
};

std::string reasonOf(std::string oiio, const std::string& printed) {
    oiio = StderrCapture::oneLine(oiio);
    if (oiio.empty()) oiio = printed;
    return oiio.empty() ? "unknown error" : oiio;
}

}  // namespace

namespace {
// OpenEXR allocates each header attribute's value at the size the header claims before it reads it
// (a 403-byte file claiming a 1.7 GB string attribute: fuzz_image_bytes, 2026-12-15). So, before
// OpenImageIO sees an EXR, its header is walked here (OpenEXR file layout: magic, version, then per
// part attributes "name\0type\0" + int32 size + value, a part ended by an empty name, multi-part
// files by an empty part): every claimed size must fit in what the file holds. Returns "" or why not.
std::string exrHeaderProblem(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char*>(head), 8)) return "";
    if (!(head[0] == 0x76 && head[1] == 0x2f && head[2] == 0x31 && head[3] == 0x01)) return "";  // not EXR
    std::error_code ec;
    const auto fileSize = static_cast<int64_t>(fs::file_size(path, ec));
    if (ec) return "";
    const bool multipart = (head[5] & 0x10) != 0;  // version flags, bit 12
    auto readName = [&](std::string& out) {
        out.clear();
        for (char c; in.get(c);) {
            if (c == '\0') return true;
            if (out.size() >= 255) return false;
            out.push_back(c);
        }
        return false;
    };
    constexpr int kMaxAttributes = 100000;
    for (int part = 0, attributes = 0; part < kMaxAttributes; ++part) {
        std::string name, type;
        bool first = true;
        for (;; first = false) {
            if (!readName(name)) return "the header ends inside an attribute name";
            if (name.empty()) break;  // end of this part's header
            if (++attributes > kMaxAttributes) return "more than 100000 header attributes";
            if (!readName(type)) return fmt::format("the header ends inside attribute \"{}\"", name);
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4)) return fmt::format("the header ends inside attribute \"{}\"", name);
            const int64_t size = int64_t(int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24));
            const int64_t at = static_cast<int64_t>(in.tellg());
            if (size < 0 || at < 0 || size > fileSize - at)
                return fmt::format("header attribute \"{}\" claims {} bytes, more than the file's {}", name, size, fileSize);
            in.seekg(size, std::ios::cur);
        }
        if (!multipart || first) break;  // one part, or the empty header ending a multi-part list
    }
    return "";
}
// Opens `path` for reading, or throws the one-line ImageError (a folder, a corrupt EXR header, what
// OpenImageIO says) with whatever it printed captured.
ImageInput::unique_ptr openImage(const std::string& path, StderrCapture& capture) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw ImageError(fmt::format("{}: cannot read image: it is a folder", path));
    if (const std::string why = exrHeaderProblem(path); !why.empty())
        throw ImageError(fmt::format("{}: cannot read image: corrupt EXR: {}", path, why));
    auto in = ImageInput::open(path);
    if (!in) {
        const std::string why = OIIO::geterror();
        throw ImageError(fmt::format("{}: cannot read image: {}", path, reasonOf(why, capture.release())));
    }
    return in;
}
}  // namespace

Image readImage(const std::string& path, int firstChannel, int channelCount) {
    StderrCapture capture;
    auto in = openImage(path, capture);
    // The header's claims are checked before a single pixel is allocated (an image bomb's header
    // says 100000 x 100000; its file is a few hundred bytes).
    const ImageSpec& spec = in->spec();
    const int64_t pixels = int64_t(spec.width) * int64_t(spec.height);
    if (spec.width < 1 || spec.height < 1 || spec.width > kImageMaxSide || spec.height > kImageMaxSide ||
        pixels > kImageMaxPixels || spec.depth > 1)
        throw ImageError(fmt::format("{}: {} x {} pixels{}; plab reads images up to {} pixels a side and {} "
                                     "pixels in all",
                                     path, spec.width, spec.height, spec.depth > 1 ? " (a volume)" : "",
                                     kImageMaxSide, kImageMaxPixels));
    if (spec.nchannels < 1) throw ImageError(fmt::format("{}: the image has no channels", path));
    if (firstChannel < 0 || firstChannel >= spec.nchannels)
        throw ImageError(fmt::format("{}: channel {} requested but the image has {}", path, firstChannel,
                                     spec.nchannels));
    const int available = spec.nchannels - firstChannel;
    const int count = std::min(channelCount < 0 ? available : std::min(channelCount, available), 4);
    Image image(spec.width, spec.height, count);
    const bool ok =
        in->read_image(0, 0, firstChannel, firstChannel + count, TypeDesc::FLOAT, image.pixels.data());
    const std::string why = ok ? std::string() : in->geterror();
    in.reset();                     // closing may print, too
    (void)OIIO::geterror();         // nothing left for OIIO to print at exit
    const std::string printed = capture.release();
    if (!ok) throw ImageError(fmt::format("{}: cannot decode image: {}", path, reasonOf(why, printed)));
    return image;
}

int imageChannelCount(const std::string& path) {
    StderrCapture capture;
    auto in = openImage(path, capture);
    const int channels = in->spec().nchannels;
    in.reset();
    (void)OIIO::geterror();
    return channels;
}

namespace {

// Encodes `image` into memory in the format `path`'s extension names; the bytes then go to disk
// through writeFileAtomically, which checks every write (OpenImageIO's own file writers do not
// report a full disk: they left an empty file and said nothing).
std::vector<unsigned char> encode(const Image& image, const std::string& path, TypeDesc type, bool sRGB,
                                  const std::vector<std::string>& channelNames = {}) {
    StderrCapture capture;
    auto out = ImageOutput::create(path);
    if (!out) {
        const std::string why = OIIO::geterror();
        throw WriteError(fmt::format("{}: cannot write: {}", path, reasonOf(why, capture.release())));
    }
    if (!out->supports("ioproxy"))
        throw WriteError(fmt::format("{}: cannot write: the {} writer cannot encode to memory; use .png or .exr",
                                     path, out->format_name()));
    std::vector<unsigned char> bytes;
    Filesystem::IOVecOutput memory(bytes);
    ImageSpec spec(image.width, image.height, image.channels, type);
    if (sRGB) spec.attribute("oiio:ColorSpace", "sRGB");
    if (channelNames.size() == size_t(image.channels)) spec.channelnames = channelNames;
    bool ok = out->set_ioproxy(&memory) && out->open(path, spec);
    ok = ok && out->write_image(TypeDesc::FLOAT, image.pixels.data());
    ok = out->close() && ok;
    const std::string why = ok ? std::string() : out->geterror();
    out.reset();
    (void)OIIO::geterror();
    const std::string printed = capture.release();
    if (!ok) throw WriteError(fmt::format("{}: cannot write: {}", path, reasonOf(why, printed)));
    return bytes;
}

void writeEncoded(const std::vector<unsigned char>& bytes, const std::string& path) {
    writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                        {.createParents = true});
}

}  // namespace

void writePng8(const Image& image, const std::string& path) {
    Image clamped = image;
    for (float& v : clamped.pixels) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    writeEncoded(encode(clamped, path, TypeDesc::UINT8, true), path);
}

void writeImage(const Image& image, const std::string& path, const std::vector<std::string>& channelNames) {
    writeEncoded(encode(image, path, TypeDesc::FLOAT, false, channelNames), path);
}

namespace {
// A depth map (1 = deepest, as many bakers and tutorials write it) as a height map.
HeightMap inverted(const HeightMap& m) {
    std::vector<float> texels(size_t(m.width()) * size_t(m.height()));
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) texels[size_t(y) * size_t(m.width()) + size_t(x)] = 1.0f - m.texel(x, y, Wrap::Clamp);
    return HeightMap(m.width(), m.height(), std::move(texels));
}

// IEC 61966-2-1 sRGB decoding of one channel value in [0, 1].
float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
}  // namespace

HeightMap loadHeightMap(const HeightMapSource& source) {
    if (!source.file) {
        try {
            const HeightMap m = generateHeightMap(source.generator);
            return source.invert ? inverted(m) : m;
        } catch (const std::invalid_argument& e) {
            throw ImageError(e.what());
        }
    }
    const std::string& path = *source.file;
    const Image image = readImage(path, source.channel, 1);
    std::vector<float> texels(size_t(image.width) * image.height);
    float lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const float v = image.at(x, y, 0);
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
    if (source.invert)
        for (float& v : texels) v = 1.0f - v;
    return HeightMap(image.width, image.height, std::move(texels));
}

Image loadAlbedo(const AlbedoSource& source, const HeightMap& heightMap) {
    if (source.file) {
        // Colour files are sRGB-encoded whatever their bit depth; the shader lights and blends in
        // linear and encodes once at the end. (Heights and, later, normals stay as stored: linear.)
        Image image = readImage(*source.file, 0, 3);
        Image rgb(image.width, image.height, 3);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                for (int c = 0; c < 3; ++c)
                    rgb.at(x, y, c) = srgbToLinear(std::clamp(image.at(x, y, std::min(c, image.channels - 1)), 0.0f, 1.0f));
        return rgb;
    }
    if (source.generator == "constant") {
        Image rgb(1, 1, 3);
        for (int c = 0; c < 3; ++c) rgb.at(0, 0, c) = source.color[c];
        return rgb;
    }
    return deriveAlbedo(heightMap);
}

Image loadNormalMap(const NormalMapSource& source) {
    // Linear: a normal map's values are vector components, not colours, whatever the file's bit
    // depth or colour-space tag (readImage converts to float without any colour transform).
    const Image image = readImage(source.file, 0, 3);
    if (image.channels < 3)
        throw ImageError(fmt::format("{}: a normal map needs 3 channels (RGB); the image has {}", source.file,
                                     image.channels));
    return decodeNormalMap(image, source.convention);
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
