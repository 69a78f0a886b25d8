// The documented ranges of every user-facing number (docs/design.md "Out-of-range input and
// stability"). One table read by the preset reader (error, exit 2), the command line, the UI
// sliders and the core's own clamps, so no caller can push a technique outside what its shader and
// CPU twin are proven for.
#pragma once

#include <algorithm>
#include <cmath>

namespace plab {

struct ParamRange {
    const char* key;  // JSON / command-line spelling
    double min;
    double max;
    bool contains(double v) const { return std::isfinite(v) && v >= min && v <= max; }
    // Non-finite input maps to `fallback` (itself clamped): clamping NaN must not yield NaN.
    double clamp(double v, double fallback) const {
        return std::isfinite(v) ? std::clamp(v, min, max) : std::clamp(fallback, min, max);
    }
};

// Hard cap on every loop in every technique, CPU and GLSL alike (shaders/techniques/common.glsl
// repeats it as PLAB_MAX_STEPS_CAP; a test checks they match).
inline constexpr int kMaxStepsCap = 256;
inline constexpr int kMaxRefineCap = 32;
// maxmip counts pyramid nodes and patch tests, not layers (PLAB_MAXMIP_CAP).
inline constexpr int kMaxmipCap = 1024;

inline constexpr ParamRange kHeightScaleRange{"height_scale", 0.0, 10.0};  // uv units
inline constexpr ParamRange kReferencePlaneRange{"reference_plane", 0.0, 1.0};
inline constexpr ParamRange kMinStepsRange{"min_steps", 1, kMaxStepsCap};
inline constexpr ParamRange kMaxStepsRange{"max_steps", 1, kMaxStepsCap};
inline constexpr ParamRange kRefineStepsRange{"refine_steps", 0, kMaxRefineCap};
inline constexpr ParamRange kConeStepsRange{"cone_steps", 1, kMaxStepsCap};
inline constexpr ParamRange kDistanceStepsRange{"distance_steps", 1, kMaxStepsCap};
inline constexpr ParamRange kMaxmipStepsRange{"maxmip_steps", 1, kMaxmipCap};
// Footprint limits, screen pixels (0 = off).
inline constexpr ParamRange kLayersPerPxRange{"layers_per_px", 0, 64};
inline constexpr ParamRange kMaxmipLodPxRange{"maxmip_lod_px", 0, 64};
inline constexpr ParamRange kFilterReadsRange{"filter_reads", 0, 1};
// Height layers of the distance volume (its u, v resolution is the map's; core/distance_volume.h
// caps its bytes).
inline constexpr ParamRange kDistanceLayersRange{"distance_layers", 1, 256};

inline constexpr ParamRange kMapSizeRange{"size", 1, 4096};  // texels per side, generators
inline constexpr ParamRange kRenderSizeRange{"size", 1, 8192};  // pixels per side
inline constexpr ParamRange kElevationRange{"elevation_deg", -90.0, 90.0};
inline constexpr ParamRange kAzimuthRange{"azimuth_deg", -360.0, 360.0};
inline constexpr ParamRange kDistanceRange{"distance", 0.05, 1000.0};
inline constexpr ParamRange kTargetRange{"target", -1e6, 1e6};  // camera target, world units
inline constexpr ParamRange kFovRange{"fov_deg", 1.0, 170.0};
inline constexpr ParamRange kOrthoHeightRange{"ortho_height", 1e-3, 1000.0};
inline constexpr ParamRange kUvScaleRange{"uv_scale", 1e-3, 65536.0};
inline constexpr ParamRange kUvOffsetRange{"uv_offset", -1e6, 1e6};
inline constexpr ParamRange kSegmentsRange{"segments", 3, 1024};
inline constexpr ParamRange kUnitRange{"", 0.0, 1.0};
inline constexpr ParamRange kIntensityRange{"intensity", 0.0, 100.0};
// The editor's frame budget while interacting, milliseconds (`plab edit --frame-budget`, core/frame_budget.h).
inline constexpr ParamRange kFrameBudgetRange{"frame_budget", 5.0, 1000.0};

}  // namespace plab
