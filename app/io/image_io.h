// Images to and from files through OpenImageIO: height maps (8/16-bit PNG, EXR, a chosen
// channel), albedo, 8-bit PNG output (atomic), and image comparison for replay.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"

namespace plab {

struct ImageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// All channels as float; 8/16-bit normalised to [0, 1] by OpenImageIO.
Image readImage(const std::string& path);
// Writes 8-bit RGB(A) PNG (values clamped to [0, 1], taken as already encoded) via a temporary file.
void writePng8(const Image& image, const std::string& path);
// Writes float EXR/TIFF etc. by extension (debug and diff outputs).
void writeImage(const Image& image, const std::string& path);

// The height map a preset asks for: generated, or read from file (channel chosen; float files
// outside [0, 1] or non-finite refused, naming the file, unless `normalize`).
HeightMap loadHeightMap(const HeightMapSource& source);
// The albedo (RGB): derived from the height map, constant, or read from file.
Image loadAlbedo(const AlbedoSource& source, const HeightMap& heightMap);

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
