// A line plot written as PNG through OpenImageIO (render_line / render_box / render_text): log or
// linear axes with decade ticks, one polyline per series with markers, a highlighted series, a
// legend. What `plab bench --plot` draws; not a general charting library.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace plab {

struct PlotSeries {
    std::string label;
    std::vector<std::pair<double, double>> points;  // (x, y), drawn in the given order
    std::array<float, 3> color{0.2f, 0.2f, 0.2f};
    bool highlight = false;  // drawn first, as a wide band under the others, hollow markers
};

struct PlotSpec {
    std::string title;
    std::string xLabel;
    std::string yLabel;
    bool logX = true;
    bool logY = true;
    int width = 1100;
    int height = 760;
    std::vector<PlotSeries> series;
    std::vector<std::string> notes;  // lines under the legend
};

// Throws ImageError (io/image_io.h) when the font or the file cannot be used.
void writePlot(const PlotSpec& spec, const std::string& path);

}  // namespace plab
