// `plab probe PRESET (--pixel X,Y | --uv U,V --eye X,Y,Z) [--technique T]`: one fragment as JSON
// (docs/design.md "plab probe output"): the exact hit and each technique's uv, error, steps, samples.
// --pixel renders the preset (as `plab render` does) and takes To and E from the shader's float
// targets at that pixel, so the probe runs on exactly what the GPU saw.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/common.h"
#include "core/screen_error.h"
#include "core/swim.h"
#include "core/probe.h"
#include "core/technique_table.h"

namespace plab::cli {

namespace {
struct ProbeOptions {
    std::string preset;
    std::vector<int> pixel;         // X,Y
    std::vector<double> footprint;  // DUDX,DVDX,DUDY,DVDY
    std::vector<double> uv;         // U,V
    std::vector<double> eye;        // X,Y,Z
    std::string technique;
    SizeOption size;
    // --max-steps etc.: one per step setting of the technique table, by the setting's index there.
    std::vector<std::optional<int>> steps = std::vector<std::optional<int>>(techniqueSettings().size());
};

nlohmann::json nullable(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

int runProbe(const ProbeOptions& o, const GlobalOptions& global) {
    const bool byPixel = !o.pixel.empty();
    if (byPixel == (!o.uv.empty() || !o.eye.empty()))
        throw UsageError("probe: give either --pixel X,Y or both --uv U,V and --eye X,Y,Z");
    if (!byPixel && (o.uv.empty() || o.eye.empty())) throw UsageError("probe: --uv and --eye go together");
    LoadedScene scene = loadScene(o.preset);
    if (given(o.size)) scene.preset.renderSize = sizeOf(o.size);
    for (size_t i = 0; i < o.steps.size(); ++i)
        if (o.steps[i]) techniqueSettings()[i].set(scene.preset.technique, *o.steps[i]);

    std::vector<TechniqueKind> kinds;
    if (!o.technique.empty()) {
        const auto kind = techniqueFromName(o.technique);
        if (!kind)
            throw UsageError(fmt::format("--technique {}: unknown (known: {})", o.technique, techniqueNameList()));
        kinds.push_back(*kind);
    } else {
        for (int k = 0; k < kTechniqueCount; ++k) kinds.push_back(TechniqueKind(k));
    }

    glm::vec2 To(0.0f);
    glm::vec3 E(0.0f);
    // The pixel's footprint J = dTo/d(x, y) (core/screen_error.h): from the targets for --pixel,
    // from --footprint for --uv/--eye, else none (error_px null).
    std::optional<glm::dmat2> footprint;
    glm::vec4 techniqueFootprint(0.0f);  // the footprint limits' input (core/technique.h)
    if (!o.footprint.empty()) {
        if (byPixel) throw UsageError("--footprint: only with --uv/--eye (--pixel takes the pixel's own)");
        const std::vector<double>& f = o.footprint;
        footprint = glm::dmat2(f[0], f[1], f[2], f[3]);  // columns dTo/dx, dTo/dy
    }
    nlohmann::ordered_json out;
    out["plab_probe"] = 1;
    if (byPixel) {
        const std::vector<int>& p = o.pixel;
        const glm::ivec2 size = scene.preset.renderSize;
        if (p[0] < 0 || p[1] < 0 || p[0] >= size.x || p[1] >= size.y)
            throw UsageError(fmt::format("--pixel {},{}: must be inside the {}x{} image", p[0], p[1], size.x, size.y));
        Headless gl(global);
        gl.renderer.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
        gl.renderer.setCountCost(true);  // the footprint target: what the technique read there
        gl.renderer.render();
        const RenderTargets t = gl.renderer.readback(true);
        const int x = int(p[0]), y = int(p[1]);
        if (!t.covered(x, y))
            throw UsageError(fmt::format("--pixel {},{}: the background, no surface there", x, y));
        To = {t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3)};
        E = {t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2)};
        out["pixel"] = {x, y};
        footprint = footprintAt(t.uvTo, x, y);
        techniqueFootprint = t.techniqueFootprint(x, y);
        out["gpu"] = {{"technique", techniqueName(scene.preset.technique.kind)},
                      {"uv", {t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1)}},
                      {"steps", int(t.eyeSteps.at(x, y, 3))}};
    } else {
        const std::vector<double>& uv = o.uv;
        const std::vector<double>& eye = o.eye;
        To = {float(uv[0]), float(uv[1])};
        E = {float(eye[0]), float(eye[1]), float(eye[2])};
    }

    const ExactHitSolver solver(scene.heightMap, scene.preset.wrap);
    if (footprint && !byPixel) techniqueFootprint = footprintOf(*footprint);
    const ProbeResult r = probeFragment(scene.preset.technique, solver, To, E, kinds, techniqueFootprint);
    out["to"] = {r.To.x, r.To.y};
    out["eye"] = {r.eyeTS.x, r.eyeTS.y, r.eyeTS.z};
    out["height_map"] = {scene.heightMap.width(), scene.heightMap.height()};
    if (footprint)
        out["footprint"] = {{(*footprint)[0][0], (*footprint)[0][1]}, {(*footprint)[1][0], (*footprint)[1][1]}};
    else
        out["footprint"] = nullptr;
    if (r.exact.found()) {
        out["exact"] = {{"uv", {r.exact.uv.x, r.exact.uv.y}}, {"z", r.exact.z}};
    } else {
        out["exact"] = nullptr;
        out["exact_status"] = r.exact.status == ExactStatus::BudgetReached ? "budget_reached" : "not_front_facing";
    }
    nlohmann::ordered_json techniques = nlohmann::ordered_json::object();
    for (const ProbedTechnique& p : r.techniques) {
        // Swim and flattening per degree of elevation (core/swim.h); null where the view cannot tilt.
        TechniqueSettings settings = scene.preset.technique;
        settings.kind = p.kind;
        // Empty for a technique that reads no structure; cached for the others.
        const TechniqueResources res = techniqueResources(settings, scene.heightMap, scene.preset.wrap);
        const std::optional<ViewMotion> motion =
            viewMotion(settings, scene.heightMap, scene.preset.wrap, res, solver, To, E, 0.5, techniqueFootprint);
        nlohmann::ordered_json swim = nullptr;
        if (motion) {
            const SwimSplit st = swimTexels(*motion, scene.heightMap.width(), scene.heightMap.height());
            const std::optional<SwimSplit> sp = footprint ? swimPixels(*motion, *footprint) : std::nullopt;
            swim = {{"swim_texels_per_deg", st.swim},
                    {"flattening_texels_per_deg", st.flattening},
                    {"swim_px_per_deg", sp ? nlohmann::ordered_json(sp->swim) : nlohmann::ordered_json(nullptr)},
                    {"flattening_px_per_deg", sp ? nlohmann::ordered_json(sp->flattening) : nlohmann::ordered_json(nullptr)}};
        }
        nlohmann::ordered_json samples = nlohmann::ordered_json::array();
        for (const auto& s : p.result.samples) samples.push_back({s.x, s.y, s.z});
        techniques[techniqueName(p.kind)] = {{"uv", {p.result.uv.x, p.result.uv.y}},
                                             {"error_texels", nullable(p.errorTexels)},
                                             {"signed_error_texels", nullable(p.signedErrorTexels)},
                                             {"error_px", nullable(footprint && r.exact.found()
                                                                       ? errorPixels(*footprint, glm::dvec2(p.result.uv) - r.exact.uv)
                                                                       : std::nullopt)},
                                             {"steps", p.result.steps},
                                             {"fetches", p.result.fetches},
                                             {"iterations", p.result.iterations},
                                             {"swim", swim},
                                             {"samples", samples}};
    }
    out["techniques"] = techniques;
    fmt::print("{}\n", out.dump(2));
    return kExitOk;
}
}  // namespace

void registerProbe(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<ProbeOptions>();
    CLI::App* sub = app.add_subcommand("probe", "One fragment as JSON: the exact hit and each technique's answer");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    addNumbersOption(sub, "--pixel", opts->pixel, 2, "X,Y: a pixel of the image `plab render` writes, (0,0) top left");
    addNumbersOption(sub, "--uv", opts->uv, 2, "U,V: the fragment's To");
    addNumbersOption(sub, "--eye", opts->eye, 3, "X,Y,Z: E in texture space (normalised inside)");
    sub->add_option("--technique", opts->technique, "Only this technique (default: all)");
    addSizeOption(sub, "--size", opts->size, "Render size for --pixel (default: the preset's)");
    addNumbersOption(sub, "--footprint", opts->footprint, 4,
                    "DUDX,DVDX,DUDY,DVDY: with --uv/--eye, the pixel's footprint J = dTo/d(x, y) in uv per pixel, "
                    "for error_px (--pixel takes its own from the render)");
    // The step counts of the technique table: --min-steps, --max-steps, ..., --maxmip-steps.
    for (size_t i = 0; i < techniqueSettings().size(); ++i) {
        const SettingInfo& s = techniqueSettings()[i];
        if (s.role != SettingRole::Steps) continue;
        sub->add_option(s.option(), opts->steps[i], fmt::format("Override the preset's {} ({})", s.key, s.doc))
            ->check(CLI::Range(int(s.range.min), int(s.range.max)));
    }
    sub->callback([opts, &global, &exitCode] { exitCode = runProbe(*opts, global); });
}

}  // namespace plab::cli
