// Scene loading and small helpers shared by the commands.
#include "cli/common.h"


#include <fmt/format.h>

#include "core/limits.h"
#include "core/technique_table.h"
#include "gl/shader_source.h"
#include "io/image_io.h"
#include "io/preset_io.h"

namespace plab::cli {

Headless::Headless(const GlobalOptions& global)
    : context(makeHeadlessContext(global.gl)), renderer(findShaderDir(global.shaders)) {}

CLI::Option* addSizeOption(CLI::App* command, const std::string& name, SizeOption& size, const std::string& help) {
    return command->add_option(name, size, help + " (WIDTHxHEIGHT, each side in [" +
                                               std::to_string(int(kRenderSizeRange.min)) + ", " +
                                               std::to_string(int(kRenderSizeRange.max)) + "])")
        ->delimiter('x')
        ->check(CLI::Range(int(kRenderSizeRange.min), int(kRenderSizeRange.max)).description(""))
        ->type_name("WIDTHxHEIGHT");
}

CLI::Option* addShardOption(CLI::App* command, ShardOption& shard) {
    return command
        ->add_option("--shard", shard,
                     "I/N: only the presets in shard I of N (1 <= I <= N), split by a hash of each preset's path as "
                     "given, so that adding a preset moves no other")
        ->delimiter('/')
        ->type_name("I/N")
        ->check(CLI::PositiveNumber.description(""));
}

void checkShard(const ShardOption& shard) {
    if (shard.first == 0 && shard.second == 0) return;
    if (!(shard.first >= 1 && shard.first <= shard.second))
        throw UsageError(fmt::format("--shard {}/{}: I must be in [1, N]", shard.first, shard.second));
}

bool inShard(const std::string& path, const ShardOption& shard) {
    if (shard.second <= 0) return true;
    uint64_t h = 1469598103934665603ull;  // FNV-1a 64
    for (const unsigned char c : path) h = (h ^ c) * 1099511628211ull;
    return int(h % uint64_t(shard.second)) == shard.first - 1;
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
