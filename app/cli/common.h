// What every command shares: global options, the one-line error types and their exit codes, and
// loading a preset's scene (maps through io) into a headless renderer.
#pragma once

#include "core/error.h"

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"
#include "gl/renderer.h"
#include "io/scene_io.h"
#include "platform/osmesa_context.h"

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
};

// An OSMesa context and a renderer for one or more scenes.
struct Headless {
    OsmesaContext context;
    Renderer renderer;
    explicit Headless(const GlobalOptions& global);
};

// "512x384" -> (512, 384) within kRenderSizeRange; throws UsageError naming the option.
glm::ivec2 parseSize(const std::string& text, const char* option);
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
