// Heat maps of the renderer's float targets (uvTo, eyeSteps; core/image.h layout, NaN = background):
// steps taken per pixel, or error against the exact hit B (ExactHitSolver per pixel, optionally on a
// coarser grid), as an RGBA image with its legend range. Also the per-pixel error field the editor's
// accuracy panel summarises, and the same error heat map built band by band (ErrorHeatMapBands),
// which the editor's worker fills progressively. Pure (GLM + std); uploading and drawing belong to
// the editor.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "core/exact_hit.h"
#include "core/image.h"
#include "core/swim.h"
#include "core/work_control.h"

namespace plab {

// Error: texels of the map; ErrorPx: screen pixels through each pixel's footprint (core/screen_error.h);
// SwimPx: texture swim in screen pixels per degree of view change (core/swim.h).
enum class HeatMapKind { Steps, Error, ErrorPx, SwimPx };

// B at every `stride`-th pixel (both axes, from (0, 0)) of the targets; NotFrontFacing where the
// pixel is background or its E is unusable. Grid of ceil(W / stride) x ceil(H / stride).
struct ExactField {
    int width = 0, height = 0;  // of the targets
    int stride = 1;
    int gridWidth = 0, gridHeight = 0;
    std::vector<ExactHit> hits;  // gridWidth * gridHeight, row-major
};
// `control`: cancel (WorkCancelled; checked at every pixel) and the fraction of grid rows done.
ExactField exactField(const Image& uvTo, const Image& eyeSteps, const ExactHitSolver& solver, double heightScale,
                      double referencePlane, int stride = 1, const WorkControl& control = {});
// The field's layout for targets of `width` x `height` (every hit NotFrontFacing), and B for its
// grid rows [gridRowBegin, gridRowEnd): exactField is the two over every row.
ExactField exactFieldLayout(int width, int height, int stride);
void exactFieldRows(ExactField& field, const Image& uvTo, const Image& eyeSteps, const ExactHitSolver& solver,
                    double heightScale, double referencePlane, int gridRowBegin, int gridRowEnd,
                    const WorkControl& control = {});

// Per target pixel: error (texels, errorTexels) and signed error (signedErrorTexels) of the uv in
// `uvTo` against the B of the field cell holding the pixel's grid sample (stride 1: its own B);
// NaN where that is background or B undefined. `uvTo`/`eyeSteps` may be another technique's
// targets of the same view (To and E match), as the accuracy panel uses them.
struct ErrorField {
    int width = 0, height = 0;
    std::vector<float> error, signedError;  // width * height
    std::vector<float> errorPx;             // the same error in screen pixels (NaN: footprint singular)
    long long pixels = 0;     // with an error
    long long undefined = 0;  // surface pixels without B
    long long undefinedPx = 0;  // with B but a singular footprint (no px error)
};
ErrorField errorField(const Image& uvTo, const Image& eyeSteps, const ExactField& exact, int mapWidth, int mapHeight);
// Pixel rows [rowBegin, rowEnd) of `field` (sized to the targets, NaN elsewhere, as errorField
// starts), adding to its counts; they read only the exact field's grid rows of those pixel rows.
ErrorField errorFieldLayout(int width, int height);
void errorFieldRows(ErrorField& field, const Image& uvTo, const Image& eyeSteps, const ExactField& exact, int mapWidth,
                    int mapHeight, int rowBegin, int rowEnd);

// Colour ramp for x in [0, 1] (clamped): dark blue, cyan, green, yellow, red (Turbo-like).
glm::vec3 heatColour(double x);

struct HeatMapOptions {
    HeatMapKind kind = HeatMapKind::Steps;
    double legendMax = 0.0;  // top of the colour scale; 0 = the data's maximum (at least 1)
    float alpha = 1.0f;      // of surface pixels; background pixels are transparent
};

struct HeatMapImage {
    Image rgba;                // targets' size, 4 channels in [0, 1], linear (no sRGB)
    double legendMin = 0.0, legendMax = 1.0;  // value at colour 0 and at colour 1 (values above saturate)
    double dataMax = 0.0;      // largest value over the surface
    long long pixels = 0;      // surface pixels coloured
    long long undefined = 0;   // surface pixels without a value (error: B undefined), drawn grey
};

// Steps: eyeSteps.w per pixel. Error: `errors` (an errorField of the same targets) per pixel.
HeatMapImage buildHeatMap(const Image& eyeSteps, const ErrorField* errors, const HeatMapOptions& options);
// SwimPx: each surface pixel of `eyeSteps` coloured by its swim field cell (undefined: grey).
HeatMapImage buildSwimHeatMap(const Image& eyeSteps, const SwimField& swim, const HeatMapOptions& options);

// The error heat map of one frame's targets, computed a band of grid rows at a time: each step()
// finds B for the next rows, their pixels' errors and, when the legend is fixed (legendMax > 0),
// their colours, so the finished rows can be shown while the rest is computed. Once done(),
// image() and errors() equal buildHeatMap(eyeSteps, errorField(exactField(...)), options) exactly
// (with an automatic legend nothing is coloured before the last band: colours need the maximum).
// Not thread-aware: one thread steps it; rows below rowsFinal() are not written again.
class ErrorHeatMapBands {
public:
    ErrorHeatMapBands(Image uvTo, Image eyeSteps, double heightScale, double referencePlane, int stride, int mapWidth,
                      int mapHeight, HeatMapOptions options);
    // The next `gridRows` (at least 1) grid rows; throws WorkCancelled when `control` says so (the
    // rows already final stay final). Returns rowsFinal().
    int step(const ExactHitSolver& solver, int gridRows, const WorkControl& control = {});
    // The targets' rows that step(gridRows) reads: [0, n). A caller that reads the targets back a
    // band at a time (the editor) supplies rows with setRows before stepping past them.
    int rowsNeeded(int gridRows) const;
    // Target rows [rowBegin, rowBegin + uvToRows.height) from images of the targets' width holding
    // just those rows; only rows no step has read yet may be set.
    void setRows(int rowBegin, const Image& uvToRows, const Image& eyeStepsRows);
    bool done() const { return mGridRowsDone >= mExact.gridHeight; }
    int rowsFinal() const { return mRowsFinal; }  // pixel rows [0, n) of image() are final
    int gridRowsDone() const { return mGridRowsDone; }
    double fractionDone() const { return mExact.gridHeight ? double(mGridRowsDone) / mExact.gridHeight : 1.0; }
    const HeatMapImage& image() const { return mImage; }
    const ErrorField& errors() const { return mErrors; }
    const ExactField& exact() const { return mExact; }
    const HeatMapOptions& options() const { return mOptions; }

private:
    Image mUvTo, mEyeSteps;
    double mHeightScale, mReferencePlane;
    int mMapWidth, mMapHeight;
    HeatMapOptions mOptions;
    ExactField mExact;
    ErrorField mErrors;
    HeatMapImage mImage;
    int mGridRowsDone = 0, mErrorRowsDone = 0, mRowsFinal = 0;
};

}  // namespace plab
