// An accuracy budget with its unit: what `plab tune --max-error`, the bench's matched-accuracy
// summary and the editor's "cheapest that meets" button compare a p99 error against. One default,
// here, so that the number and its unit are written once.
#pragma once

#include <string>

namespace plab {

enum class ErrorUnit { Texels };

struct ErrorBudget {
    double value = 0.5;
    ErrorUnit unit = ErrorUnit::Texels;
};

inline const char* errorUnitName(ErrorUnit unit) {
    switch (unit) {
        case ErrorUnit::Texels: return "texels";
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

}  // namespace plab
