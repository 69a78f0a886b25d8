// Heat maps of the float targets and the per-pixel error field (core/heat_map.h).
#include "core/heat_map.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include <glm/glm.hpp>

#include "core/probe.h"
#include "core/screen_error.h"

namespace plab {

namespace {
bool surfaceAt(const Image& uvTo, int x, int y) {
    return std::isfinite(uvTo.at(x, y, 0)) && std::isfinite(uvTo.at(x, y, 2)) && std::isfinite(uvTo.at(x, y, 3));
}
}  // namespace

ExactField exactFieldLayout(int width, int height, int stride) {
    ExactField f;
    f.width = width;
    f.height = height;
    f.stride = std::max(stride, 1);
    f.gridWidth = (f.width + f.stride - 1) / f.stride;
    f.gridHeight = (f.height + f.stride - 1) / f.stride;
    f.hits.resize(size_t(f.gridWidth) * size_t(f.gridHeight));
    return f;
}

void exactFieldRows(ExactField& f, const Image& uvTo, const Image& eyeSteps, const ExactHitSolver& solver,
                    double heightScale, double referencePlane, int gridRowBegin, int gridRowEnd,
                    const WorkControl& control) {
    gridRowBegin = std::max(gridRowBegin, 0);
    gridRowEnd = std::min(gridRowEnd, f.gridHeight);
    for (int gy = gridRowBegin; gy < gridRowEnd; ++gy)
        for (int gx = 0; gx < f.gridWidth; ++gx) {
            control.throwIfCancelled();  // one relaxed load beside ~2.5 us of ray walk
            const int x = gx * f.stride, y = gy * f.stride;
            if (!surfaceAt(uvTo, x, y)) continue;  // default: NotFrontFacing
            const glm::dvec2 To(uvTo.at(x, y, 2), uvTo.at(x, y, 3));
            const glm::dvec3 E(eyeSteps.at(x, y, 0), eyeSteps.at(x, y, 1), eyeSteps.at(x, y, 2));
            f.hits[size_t(gy) * f.gridWidth + gx] = solver.intersect(To, E, heightScale, referencePlane);
        }
}

ExactField exactField(const Image& uvTo, const Image& eyeSteps, const ExactHitSolver& solver, double heightScale,
                      double referencePlane, int stride, const WorkControl& control) {
    ExactField f = exactFieldLayout(uvTo.width, uvTo.height, stride);
    for (int gy = 0; gy < f.gridHeight; ++gy) {
        exactFieldRows(f, uvTo, eyeSteps, solver, heightScale, referencePlane, gy, gy + 1, control);
        control.report(double(gy + 1) / double(f.gridHeight));
    }
    return f;
}

ErrorField errorFieldLayout(int width, int height) {
    ErrorField f;
    f.width = width;
    f.height = height;
    const size_t n = size_t(f.width) * size_t(f.height);
    f.error.assign(n, NAN);
    f.signedError.assign(n, NAN);
    f.errorPx.assign(n, NAN);
    return f;
}

void errorFieldRows(ErrorField& f, const Image& uvTo, const Image& eyeSteps, const ExactField& exact, int mapWidth,
                    int mapHeight, int rowBegin, int rowEnd) {
    if (exact.width != f.width || exact.height != f.height) return;
    rowBegin = std::max(rowBegin, 0);
    rowEnd = std::min(rowEnd, f.height);
    for (int y = rowBegin; y < rowEnd; ++y)
        for (int x = 0; x < f.width; ++x) {
            if (!surfaceAt(uvTo, x, y)) continue;
            const int sx = (x / exact.stride) * exact.stride, sy = (y / exact.stride) * exact.stride;
            const ExactHit& b = exact.hits[size_t(sy / exact.stride) * exact.gridWidth + size_t(sx / exact.stride)];
            if (!b.found() || !surfaceAt(uvTo, sx, sy)) {
                ++f.undefined;
                continue;
            }
            // The sample pixel's answer stands for its cell, so error and B belong to one fragment.
            const glm::dvec2 uv(uvTo.at(sx, sy, 0), uvTo.at(sx, sy, 1));
            const glm::dvec3 E(eyeSteps.at(sx, sy, 0), eyeSteps.at(sx, sy, 1), eyeSteps.at(sx, sy, 2));
            const size_t i = size_t(y) * f.width + x;
            f.error[i] = float(errorTexels(uv, b.uv, mapWidth, mapHeight));
            f.signedError[i] = float(signedErrorTexels(uv, b.uv, E, mapWidth, mapHeight));
            // The sample pixel's footprint, like its answer (it reads the rows beside it: see
            // ErrorHeatMapBands::rowsNeeded).
            std::optional<double> px;
            if (const std::optional<glm::dmat2> J = footprintAt(uvTo, sx, sy)) px = errorPixels(*J, uv - b.uv);
            if (px) f.errorPx[i] = float(*px);
            else ++f.undefinedPx;
            ++f.pixels;
        }
}

ErrorField errorField(const Image& uvTo, const Image& eyeSteps, const ExactField& exact, int mapWidth, int mapHeight) {
    ErrorField f = errorFieldLayout(uvTo.width, uvTo.height);
    errorFieldRows(f, uvTo, eyeSteps, exact, mapWidth, mapHeight, 0, f.height);
    return f;
}

glm::vec3 heatColour(double x) {
    // Piecewise-linear through five stops; perceptually ordered dark -> bright -> hot.
    static const glm::vec3 kStops[] = {{0.19f, 0.07f, 0.23f}, {0.16f, 0.55f, 0.92f}, {0.20f, 0.85f, 0.35f},
                                       {0.97f, 0.82f, 0.19f}, {0.85f, 0.10f, 0.05f}};
    const double t = std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0) * 4.0;
    const int i = std::min(int(t), 3);
    return glm::mix(kStops[i], kStops[i + 1], float(t - i));
}

namespace {
// A surface pixel's value (NaN: none), and whether the pixel is surface at all.
// `error`: the values are the error field's, in texels or (px) screen pixels.
bool heatValue(const Image& eyeSteps, const ErrorField* errors, bool error, bool px, int x, int y, float& value) {
    if (!std::isfinite(eyeSteps.at(x, y, 2))) return false;
    const size_t i = size_t(y) * size_t(eyeSteps.width) + size_t(x);
    value = error ? (px ? errors->errorPx[i] : errors->error[i]) : eyeSteps.at(x, y, 3);
    return true;
}

double dataMaxOfRows(const Image& eyeSteps, const ErrorField* errors, bool error, bool px, int y0, int y1) {
    double m = 0.0;
    float v = 0.0f;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < eyeSteps.width; ++x)
            if (heatValue(eyeSteps, errors, error, px, x, y, v) && std::isfinite(v)) m = std::max(m, double(v));
    return m;
}

// Colours surface pixel (x, y) of `out` for value v over its legend (grey where v is not finite),
// adding to its counts.
void colourPixel(HeatMapImage& out, int x, int y, float v, float alpha) {
    glm::vec3 c(0.5f);
    if (std::isfinite(v)) {
        c = heatColour((double(v) - out.legendMin) / (out.legendMax - out.legendMin));
        ++out.pixels;
    } else {
        ++out.undefined;
    }
    out.rgba.at(x, y, 0) = c.r;
    out.rgba.at(x, y, 1) = c.g;
    out.rgba.at(x, y, 2) = c.b;
    out.rgba.at(x, y, 3) = alpha;
}

// Colours rows [y0, y1) of `out` over its legend, adding to its counts.
void colourRows(HeatMapImage& out, const Image& eyeSteps, const ErrorField* errors, bool error, bool px, float alpha,
                int y0, int y1) {
    float v = 0.0f;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < eyeSteps.width; ++x)
            if (heatValue(eyeSteps, errors, error, px, x, y, v)) colourPixel(out, x, y, v, alpha);  // else transparent
}
}  // namespace

HeatMapImage buildHeatMap(const Image& eyeSteps, const ErrorField* errors, const HeatMapOptions& options) {
    HeatMapImage out;
    const int w = eyeSteps.width, h = eyeSteps.height;
    out.rgba = Image(w, h, 4);
    const bool error = options.kind != HeatMapKind::Steps, px = options.kind == HeatMapKind::ErrorPx;
    if (error && (!errors || errors->width != w || errors->height != h)) return out;
    out.dataMax = dataMaxOfRows(eyeSteps, errors, error, px, 0, h);
    out.legendMin = 0.0;
    out.legendMax = options.legendMax > 0.0 ? options.legendMax : std::max(out.dataMax, 1.0);
    colourRows(out, eyeSteps, errors, error, px, options.alpha, 0, h);
    return out;
}

HeatMapImage buildSwimHeatMap(const Image& eyeSteps, const SwimField& swim, const HeatMapOptions& options) {
    HeatMapImage out;
    const int w = eyeSteps.width, h = eyeSteps.height;
    out.rgba = Image(w, h, 4);
    if (swim.width != w || swim.height != h) return out;
    auto surface = [&](int x, int y) { return std::isfinite(eyeSteps.at(x, y, 2)); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (surface(x, y) && std::isfinite(swim.at(x, y))) out.dataMax = std::max(out.dataMax, double(swim.at(x, y)));
    out.legendMin = 0.0;
    out.legendMax = options.legendMax > 0.0 ? options.legendMax : std::max(out.dataMax, 1e-3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (surface(x, y)) colourPixel(out, x, y, swim.at(x, y), options.alpha);  // else transparent
    return out;
}

ErrorHeatMapBands::ErrorHeatMapBands(Image uvTo, Image eyeSteps, double heightScale, double referencePlane, int stride,
                                     int mapWidth, int mapHeight, HeatMapOptions options)
    : mUvTo(std::move(uvTo)), mEyeSteps(std::move(eyeSteps)), mHeightScale(heightScale),
      mReferencePlane(referencePlane), mMapWidth(mapWidth), mMapHeight(mapHeight), mOptions(options) {
    if (mOptions.kind == HeatMapKind::Steps) mOptions.kind = HeatMapKind::Error;  // an error map, texels or px
    mExact = exactFieldLayout(mUvTo.width, mUvTo.height, stride);
    mErrors = errorFieldLayout(mUvTo.width, mUvTo.height);
    mImage.rgba = Image(mEyeSteps.width, mEyeSteps.height, 4);
    mImage.legendMin = 0.0;
    mImage.legendMax = mOptions.legendMax > 0.0 ? mOptions.legendMax : 1.0;  // auto: set at the end
}

int ErrorHeatMapBands::rowsNeeded(int gridRows) const {
    const int end = std::min(mGridRowsDone + std::max(gridRows, 1), mExact.gridHeight);
    // One row more than the sample rows: a sample's footprint (core/screen_error.h) reads the row
    // below it.
    return end >= mExact.gridHeight ? mUvTo.height : std::min(end * mExact.stride + 1, mUvTo.height);
}

void ErrorHeatMapBands::setRows(int rowBegin, const Image& uvToRows, const Image& eyeStepsRows) {
    const size_t floats = size_t(mUvTo.width) * 4;
    for (int k = 0; k < uvToRows.height && rowBegin + k < mUvTo.height; ++k) {
        const size_t to = size_t(rowBegin + k) * floats, from = size_t(k) * floats;
        std::copy_n(uvToRows.pixels.begin() + ptrdiff_t(from), floats, mUvTo.pixels.begin() + ptrdiff_t(to));
        std::copy_n(eyeStepsRows.pixels.begin() + ptrdiff_t(from), floats, mEyeSteps.pixels.begin() + ptrdiff_t(to));
    }
}

int ErrorHeatMapBands::step(const ExactHitSolver& solver, int gridRows, const WorkControl& control) {
    if (done()) return mRowsFinal;
    const int end = std::min(mGridRowsDone + std::max(gridRows, 1), mExact.gridHeight);
    // Grid rows are whole or not at all: a cancel inside one leaves them to be redone.
    exactFieldRows(mExact, mUvTo, mEyeSteps, solver, mHeightScale, mReferencePlane, mGridRowsDone, end, control);
    mGridRowsDone = end;
    // Pixel rows whose sample rows (y / stride) are all computed now.
    const int y0 = mErrorRowsDone, y1 = done() ? mErrors.height : std::min(end * mExact.stride, mErrors.height);
    errorFieldRows(mErrors, mUvTo, mEyeSteps, mExact, mMapWidth, mMapHeight, y0, y1);
    mErrorRowsDone = y1;
    const bool px = mOptions.kind == HeatMapKind::ErrorPx;
    mImage.dataMax = std::max(mImage.dataMax, dataMaxOfRows(mEyeSteps, &mErrors, true, px, y0, y1));
    if (mOptions.legendMax > 0.0) {
        colourRows(mImage, mEyeSteps, &mErrors, true, px, mOptions.alpha, y0, y1);
        mRowsFinal = y1;
    } else if (done()) {  // an automatic legend needs every row's maximum first
        mImage.legendMax = std::max(mImage.dataMax, 1.0);
        colourRows(mImage, mEyeSteps, &mErrors, true, px, mOptions.alpha, 0, mErrors.height);
        mRowsFinal = mErrors.height;
    }
    control.report(fractionDone());
    return mRowsFinal;
}

}  // namespace plab
