// An accuracy budget with its unit: what `plab tune --max-error`, the bench's matched-accuracy
// summary and the editor's "cheapest that meets" button compare a p99 error against. One default,
// here, so that the number and its unit are written once.
#pragma once

#include <string>

namespace plab {

enum class ErrorUnit {
    Texels,  // of the height map (docs/design.md "Error of a technique")
    Pixels,  // on screen, through each pixel's footprint (core/screen_error.h)
};

struct ErrorBudget {
    double value = 0.5;
    ErrorUnit unit = ErrorUnit::Texels;
    // A bare number is a budget in texels, as every budget was before screen pixels.
    constexpr ErrorBudget(double v = 0.5, ErrorUnit u = ErrorUnit::Texels) : value(v), unit(u) {}
};

inline const char* errorUnitName(ErrorUnit unit) {
    switch (unit) {
        case ErrorUnit::Texels: return "texels";
        case ErrorUnit::Pixels: return "px";
    }
    return "?";
}

// "0.5 texels" (the shortest decimal that reads back).
inline std::string describe(const ErrorBudget& b) {
    std::string v = std::to_string(b.value);
    while (v.size() > 1 && v.back() == '0') v.pop_back();
    if (!v.empty() && v.back() == '.') v.pop_back();
    return v + " " + errorUnitName(b.unit);
}

// p99 at most half a texel over every view: where the bench calls a setting accurate.
inline constexpr ErrorBudget kDefaultErrorBudget{0.5, ErrorUnit::Texels};
// The same in screen pixels: `plab tune`'s default budget, half a pixel.
inline constexpr ErrorBudget kDefaultPixelBudget{0.5, ErrorUnit::Pixels};

}  // namespace plab
