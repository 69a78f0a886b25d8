// Images to and from files through OpenImageIO: height maps (8/16-bit PNG, EXR, a chosen
// channel), albedo, 8-bit PNG output (atomic), and image comparison for replay.
#pragma once

#include "core/error.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"

namespace plab {

struct ImageError : ErrorOf<ErrorKind::BadInput, true> {  // core/error.h
    using ErrorOf::ErrorOf;
};

// What an image file may be, checked from its header before any pixel is allocated: at most
// kImageMaxSide pixels a side and kImageMaxPixels in all (a 4096 x 4096 map), so reading one costs
// at most 4 x 4 x kImageMaxPixels bytes (256 MiB) for the float pixels plus the codec's buffers.
inline constexpr int kImageMaxSide = 16384;
inline constexpr int64_t kImageMaxPixels = int64_t(4096) * 4096;

// Channels [firstChannel, firstChannel + channelCount) (-1: all there are; at most 4) as float;
// 8/16-bit normalised to [0, 1] by OpenImageIO. Errors (ImageError) name the file and say why in
// one line; nothing is printed (the codecs' own stderr output is folded into the message).
Image readImage(const std::string& path, int firstChannel = 0, int channelCount = -1);
// The channel count from the file's header (no pixels read); ImageError when it cannot be opened.
int imageChannelCount(const std::string& path);
// Writes 8-bit RGB(A) PNG (values clamped to [0, 1], taken as already encoded): encoded in memory,
// then written by writeFileAtomically (io/atomic_file.h; WriteError on failure, old file kept).
void writePng8(const Image& image, const std::string& path);
// Writes float images by extension (.exr; any format OpenImageIO can encode to memory), likewise.
// `channelNames`: one per channel ("R", "G"...); empty: OpenImageIO's defaults.
void writeImage(const Image& image, const std::string& path, const std::vector<std::string>& channelNames = {});

// The height map a preset asks for: generated, or read from file (channel chosen; float files
// outside [0, 1] or non-finite refused, naming the file, unless `normalize`).
HeightMap loadHeightMap(const HeightMapSource& source);
// The albedo (RGB): derived from the height map, constant, or read from file.
Image loadAlbedo(const AlbedoSource& source, const HeightMap& heightMap);
// A normal map: the file's first three channels read as stored (linear, never sRGB-decoded),
// 8/16-bit normalised by OpenImageIO, float as is, then decoded into unit texture-space normals
// (core/normal_map.h decodeNormalMap). A file with fewer than 3 channels is refused, naming it.
Image loadNormalMap(const NormalMapSource& source);

struct ImageComparison {
    double meanError = 0.0;  // mean over pixels and channels of |a - b|
    double maxError = 0.0;
    int64_t failCount = 0;   // pixels with any channel differing by more than failThreshold
    double failFraction = 0.0;
    bool sizeMismatch = false;
};
ImageComparison compareImages(const Image& actual, const Image& reference, double failThreshold);
// |actual - reference| scaled by `gain`, RGB, for a person to look at.
Image diffImage(const Image& actual, const Image& reference, float gain = 8.0f);

}  // namespace plab
