// Scene loading and small helpers shared by the commands.
#include "cli/common.h"


#include <fmt/format.h>

#include "core/limits.h"
#include "core/technique_table.h"
#include "gl/shader_source.h"
#include "io/image_io.h"
#include "io/preset_io.h"

namespace plab::cli {

Headless::Headless(const GlobalOptions& global) : renderer(findShaderDir(global.shaders)) {}

CLI::Option* addSizeOption(CLI::App* command, const std::string& name, SizeOption& size, const std::string& help) {
    return command->add_option(name, size, help + " (WIDTHxHEIGHT, each side in [" +
                                               std::to_string(int(kRenderSizeRange.min)) + ", " +
                                               std::to_string(int(kRenderSizeRange.max)) + "])")
        ->delimiter('x')
        ->check(CLI::Range(int(kRenderSizeRange.min), int(kRenderSizeRange.max)).description(""))
        ->type_name("WIDTHxHEIGHT");
}

Image rgbOf(const Image& rgba) {
    Image rgb(rgba.width, rgba.height, 3);
    for (int y = 0; y < rgba.height; ++y)
        for (int x = 0; x < rgba.width; ++x)
            for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = rgba.at(x, y, c);
    return rgb;
}

std::string buildOutputDir() { return PLAB_BINARY_DIR; }

std::string techniqueHelp() {
    std::string out = "Techniques (a preset's technique.name; plab probe --technique):\n";
    for (const TechniqueInfo& t : techniques()) {
        std::vector<std::string> reads;
        for (const SettingUse& u : t.settings) reads.emplace_back(u.setting->key);
        out += fmt::format("  {:<16}{}\n", t.name, t.summary);
        if (!reads.empty()) out += fmt::format("  {:<16}reads {}\n", "", fmt::join(reads, ", "));
    }
    out += "Technique settings (a preset's technique keys; plab probe --max-steps N etc. override the step counts):\n";
    for (const SettingInfo& s : techniqueSettings()) {
        const std::string value =
            fmt::format("{} in [{}, {}], default {}", s.integer() ? "integer" : "number", s.range.min,
                        s.range.max, float(s.defaultValue()));  // as the preset's float holds it
        out += fmt::format("  {:<22}{}\n  {:<22}{}\n", s.key, value, "", s.doc);
    }
    return out;
}

}  // namespace plab::cli
