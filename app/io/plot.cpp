// writePlot: axes, decade ticks and grid, series polylines with markers, legend, labels.
#include "io/plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fontconfig/fontconfig.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include "io/image_io.h"

namespace plab {
using namespace OIIO;

namespace {

// The labels' font, found through fontconfig: the best match for "DejaVu Sans" (the one the plots
// were drawn with; Debian's fonts-dejavu-core), else for "sans-serif"; "" when neither names a
// file that exists.
std::string plotFont() {
    static const std::string path = [] {
        if (!FcInit()) return std::string();
        for (const char* name : {"DejaVu Sans", "sans-serif"}) {
            FcPattern* pattern = FcNameParse(reinterpret_cast<const FcChar8*>(name));
            if (!pattern) continue;
            FcConfigSubstitute(nullptr, pattern, FcMatchPattern);
            FcDefaultSubstitute(pattern);
            FcResult result = FcResultNoMatch;
            FcPattern* match = FcFontMatch(nullptr, pattern, &result);
            std::string file;
            FcChar8* found = nullptr;
            if (match && FcPatternGetString(match, FC_FILE, 0, &found) == FcResultMatch && found)
                file = reinterpret_cast<const char*>(found);
            if (match) FcPatternDestroy(match);
            FcPatternDestroy(pattern);
            std::error_code ec;
            if (!file.empty() && std::filesystem::is_regular_file(file, ec)) return file;
        }
        return std::string();
    }();
    return path;
}

struct Axis {
    double lo, hi;
    bool log;
    double map(double v) const {  // to [0, 1]
        const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
        const double x = log ? std::log10(v) : v;
        return (x - a) / (b - a);
    }
};

Axis makeAxis(double lo, double hi, bool log) {
    if (log) {
        lo = std::pow(10.0, std::floor(std::log10(lo)));
        hi = std::pow(10.0, std::ceil(std::log10(hi)));
        if (hi <= lo) hi = lo * 10.0;
    } else {
        if (hi <= lo) hi = lo + 1.0;
        const double pad = (hi - lo) * 0.05;
        lo -= pad;
        hi += pad;
    }
    return {lo, hi, log};
}

std::string tickLabel(double v) {
    if (v >= 1000 || v < 0.001) return fmt::format("{:.0e}", v);
    return fmt::format("{:g}", v);
}

void thickLine(ImageBuf& img, int x1, int y1, int x2, int y2, const float* c, int width) {
    for (int dx = -(width / 2); dx <= width / 2; ++dx)
        for (int dy = -(width / 2); dy <= width / 2; ++dy)
            ImageBufAlgo::render_line(img, x1 + dx, y1 + dy, x2 + dx, y2 + dy, cspan<float>(c, 3));
}

}  // namespace

void writePlot(const PlotSpec& spec, const std::string& path) {
    const std::string font = plotFont();
    if (font.empty())
        throw ImageError(fmt::format("{}: no font for the plot's labels (fontconfig matches none for \"DejaVu Sans\" or "
                                     "\"sans-serif\"; install fonts-dejavu-core)",
                                     path));
    const char* kFont = font.c_str();
    ImageBuf img(ImageSpec(spec.width, spec.height, 3, TypeDesc::FLOAT));
    const float white[3] = {1, 1, 1}, black[3] = {0.1f, 0.1f, 0.1f}, grid[3] = {0.88f, 0.88f, 0.88f},
                gray[3] = {0.35f, 0.35f, 0.35f};
    ImageBufAlgo::fill(img, cspan<float>(white, 3));

    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const auto& s : spec.series)
        for (auto [x, y] : s.points) {
            if (!(std::isfinite(x) && std::isfinite(y)) || (spec.logX && x <= 0) || (spec.logY && y <= 0)) continue;
            xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
        }
    if (!std::isfinite(xlo)) xlo = 1, xhi = 10, ylo = 1, yhi = 10;
    const Axis ax = makeAxis(xlo, xhi, spec.logX), ay = makeAxis(ylo, yhi, spec.logY);

    const int left = 90, right = spec.width - 260, top = 60, bottom = spec.height - 80;
    auto px = [&](double x) { return left + int(std::lround(ax.map(x) * (right - left))); };
    auto py = [&](double y) { return bottom - int(std::lround(ay.map(y) * (bottom - top))); };

    // Grid and ticks: decades (log) or 5 divisions (linear).
    auto ticks = [](const Axis& a) {
        std::vector<double> t;
        if (a.log) {
            // Decades, and 2 and 5 between them when the axis spans few decades.
            const bool dense = a.hi / a.lo <= 1000.0;
            for (double v = a.lo; v <= a.hi * 1.0001; v *= 10)
                for (double m : {1.0, 2.0, 5.0})
                    if ((m == 1.0 || dense) && v * m <= a.hi * 1.0001) t.push_back(v * m);
        }
        else
            for (int k = 0; k <= 5; ++k) t.push_back(a.lo + (a.hi - a.lo) * k / 5.0);
        return t;
    };
    for (double v : ticks(ax)) {
        ImageBufAlgo::render_line(img, px(v), top, px(v), bottom, cspan<float>(grid, 3));
        ImageBufAlgo::render_text(img, px(v), bottom + 22, tickLabel(v), 15, kFont, cspan<float>(gray, 3),
                                  ImageBufAlgo::TextAlignX::Center);
    }
    for (double v : ticks(ay)) {
        ImageBufAlgo::render_line(img, left, py(v), right, py(v), cspan<float>(grid, 3));
        ImageBufAlgo::render_text(img, left - 8, py(v) + 5, tickLabel(v), 15, kFont, cspan<float>(gray, 3),
                                  ImageBufAlgo::TextAlignX::Right);
    }
    ImageBufAlgo::render_box(img, left, top, right, bottom, cspan<float>(black, 3));
    ImageBufAlgo::render_text(img, (left + right) / 2, 36, spec.title, 22, kFont, cspan<float>(black, 3),
                              ImageBufAlgo::TextAlignX::Center);
    ImageBufAlgo::render_text(img, (left + right) / 2, spec.height - 30, spec.xLabel, 17, kFont,
                              cspan<float>(black, 3), ImageBufAlgo::TextAlignX::Center);
    // No rotated text in OIIO: the y label sits above the axis.
    ImageBufAlgo::render_text(img, 12, top - 14, spec.yLabel, 17, kFont, cspan<float>(black, 3));

    // Series: the highlighted one first, as a wide band under the others, so no curve hides.
    for (int pass = 0; pass < 2; ++pass)
        for (const auto& s : spec.series) {
            if (s.highlight != (pass == 0)) continue;
            const float* c = s.color.data();
            const int width = s.highlight ? 9 : 2;
            bool have = false;
            int lx = 0, ly = 0;
            for (auto [x, y] : s.points) {
                if (!(std::isfinite(x) && std::isfinite(y)) || (spec.logX && x <= 0) || (spec.logY && y <= 0)) continue;
                const int X = px(x), Y = py(y);
                if (have) thickLine(img, lx, ly, X, Y, c, width);
                const int m = s.highlight ? 9 : 4;
                if (s.highlight) ImageBufAlgo::render_box(img, X - m, Y - m, X + m, Y + m, cspan<float>(c, 3));
                else ImageBufAlgo::render_box(img, X - m, Y - m, X + m, Y + m, cspan<float>(c, 3), true);
                lx = X, ly = Y, have = true;
            }
        }

    // Legend.
    int ly = top + 10;
    for (const auto& s : spec.series) {
        const float* c = s.color.data();
        thickLine(img, right + 20, ly - 5, right + 50, ly - 5, c, s.highlight ? 9 : 2);
        ImageBufAlgo::render_text(img, right + 60, ly, s.label, 16, kFont, cspan<float>(black, 3));
        ly += 24;
    }
    ly += 10;
    for (const auto& n : spec.notes) {
        ImageBufAlgo::render_text(img, right + 20, ly, n, 13, kFont, cspan<float>(gray, 3));
        ly += 18;
    }

    Image out(spec.width, spec.height, 3);
    img.get_pixels(ROI::All(), TypeDesc::FLOAT, out.pixels.data());
    writePng8(out, path);
}

}  // namespace plab
