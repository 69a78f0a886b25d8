// What every command shares: global options, the one-line error types and their exit codes, and
// loading a preset's scene (maps through io) into a headless renderer.
#pragma once

#include "core/error.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"
#include "gl/renderer.h"
#include "io/scene_io.h"
#include "platform/headless_context.h"

namespace plab::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitMismatch = 1;  // replay: a picture differs
inline constexpr int kExitBadInput = 2;  // a file, value or option is wrong
inline constexpr int kExitFailure = 3;   // the machine could not do it (no GL context, ...)

// Bad input the user can fix: printed as one line, exit 2.
struct UsageError : ErrorOf<ErrorKind::BadInput, false> {  // core/error.h
    using ErrorOf::ErrorOf;
};

struct GlobalOptions {
    std::optional<std::string> shaders;
    GlBackend gl = GlBackend::Osmesa;  // --gl osmesa|egl
};

// A headless context (OSMesa, or EGL with --gl egl) and a renderer for one or more scenes.
struct Headless {
    std::unique_ptr<HeadlessContext> context;
    Renderer renderer;
    explicit Headless(const GlobalOptions& global);
};

// WIDTHxHEIGHT options (--size, --window) as CLI11 types: two integers CLI11 splits at the 'x'
// into a std::pair, each in kRenderSizeRange (CLI11 names the option in its one-line error).
// {0, 0}: not given.
using SizeOption = std::pair<int, int>;
CLI::Option* addSizeOption(CLI::App* command, const std::string& name, SizeOption& size, const std::string& help);
inline glm::ivec2 sizeOf(const SizeOption& s) { return {s.first, s.second}; }
inline bool given(const SizeOption& s) { return s.first > 0; }
// --shard I/N (replay, bench): CLI11 splits at the '/'; {0, 0}: not given. checkShard throws
// UsageError unless 1 <= I <= N. inShard: whether a preset, by its path as given, is in shard I of
// N: FNV-1a 64 of the path modulo N is I - 1, so adding or removing a preset moves no other.
using ShardOption = std::pair<int, int>;
CLI::Option* addShardOption(CLI::App* command, ShardOption& shard);
void checkShard(const ShardOption& shard);
bool inShard(const std::string& path, const ShardOption& shard);

// "X,Y,..." options of `count` numbers (--uv, --eye, --pixel, --footprint, --pin-pixel): a vector
// CLI11 splits at the commas, exactly `count` values, each finite.
template <class T>
CLI::Option* addNumbersOption(CLI::App* command, const std::string& name, std::vector<T>& values, int count,
                              const std::string& help) {
    static const CLI::Validator finite(
        [](std::string& text) -> std::string {
            const double v = std::strtod(text.c_str(), nullptr);
            return std::isfinite(v) ? std::string() : "values must be finite, got " + text;
        },
        "FINITE");
    return command->add_option(name, values, help)
        ->delimiter(',')
        ->expected(count)
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw)
        ->check(finite);
}
// RGB of a colour target (drops alpha).
Image rgbOf(const Image& rgba);

// Where build outputs go by default (replay's actual/diff images): the build directory.
std::string buildOutputDir();

// `plab --help`'s footer: the techniques and their settings, from the technique table.
std::string techniqueHelp();

void registerRender(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerReplay(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerProbe(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerBench(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerEdit(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerVariants(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerTune(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerSchema(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerExport(CLI::App& app, const GlobalOptions& global, int& exitCode);
void registerTrialServer(CLI::App& app, const GlobalOptions& global, int& exitCode);

}  // namespace plab::cli
