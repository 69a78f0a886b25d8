// Scene loading and small helpers shared by the commands.
#include "cli/common.h"

#include <regex>

#include <fmt/format.h>

#include "core/limits.h"
#include "gl/shader_source.h"
#include "io/image_io.h"
#include "io/preset_io.h"

namespace plab::cli {

Headless::Headless(const GlobalOptions& global) : renderer(findShaderDir(global.shaders)) {}

glm::ivec2 parseSize(const std::string& text, const char* option) {
    static const std::regex re(R"(^\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re))
        throw UsageError(fmt::format("{} {}: expected WIDTHxHEIGHT, e.g. 512x512", option, text));
    const int w = std::stoi(m[1].str()), h = std::stoi(m[2].str());
    if (!kRenderSizeRange.contains(w) || !kRenderSizeRange.contains(h))
        throw UsageError(fmt::format("{} {}: each side must be in [{}, {}]", option, text, kRenderSizeRange.min,
                                     kRenderSizeRange.max));
    return {w, h};
}

Image rgbOf(const Image& rgba) {
    Image rgb(rgba.width, rgba.height, 3);
    for (int y = 0; y < rgba.height; ++y)
        for (int x = 0; x < rgba.width; ++x)
            for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = rgba.at(x, y, c);
    return rgb;
}

std::string buildOutputDir() { return PLAB_BINARY_DIR; }

}  // namespace plab::cli
