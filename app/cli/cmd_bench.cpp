// `plab bench [PRESET...] [--quick] [--json F] [--plot F.png] [--markdown F]`: the accuracy-versus-
// time sweep. For each preset, technique, setting of its cost parameter and elevation, a plane seen
// orthographically (E is the same at every pixel) is rendered through OSMesa: the time of N frames
// (glFinish + steady clock: timer queries lie on llvmpipe), each right after a frame of `flat` for
// the time ratio, and every pixel's uv (of the last frame) against the exact hit. The sweep, the
// views, the timing and the per-pixel error are measure/measure.h's (shared with the editor's
// accuracy panel); this file runs them over presets and elevations and writes the outputs.
// [SECTION] sweep definition   [SECTION] measuring   [SECTION] outputs   [SECTION] command
#include <algorithm>
#include <limits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/common.h"
#include "core/bench_stats.h"
#include "core/error_budget.h"
#include "core/technique_table.h"
#include "io/atomic_file.h"
#include "io/plot.h"
#include "measure/measure.h"

// The bench JSON's conversions for the summary types (plab's), where nlohmann's argument-dependent
// lookup finds them: in namespace plab, file-local (static).
namespace plab {
using BenchJson = nlohmann::ordered_json;
static BenchJson statsJson(double p50, double p99, double max, bool any = true) {
    return {{"p50", any ? BenchJson(p50) : BenchJson(nullptr)}, {"p99", any ? BenchJson(p99) : BenchJson(nullptr)},
            {"max", any ? BenchJson(max) : BenchJson(nullptr)}};
}

static double numberAt(const BenchJson& j, const char* key, double fallback = 0.0) {
    if (!j.is_object() || !j.contains(key)) return fallback;
    const BenchJson& v = j[key];
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw std::invalid_argument(fmt::format("\"{}\" is not a number: {}", key, v.dump()));
    return v.get<double>();
}
static long long countAt(const BenchJson& j, const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_number_integer() ? j[key].get<long long>() : 0;
}
static const BenchJson& objectAt(const BenchJson& j, const char* key) {
    static const BenchJson kNone = BenchJson::object();
    return j.is_object() && j.contains(key) && j[key].is_object() ? j[key] : kNone;
}

static void to_json(BenchJson& j, const PixelErrorSummary& e) {
    j = statsJson(e.p50, e.p99, e.max, e.pixels > 0);
    j["pixels"] = e.pixels;
    j["undefined_pixels"] = e.undefinedPixels;
}
static void from_json(const BenchJson& j, PixelErrorSummary& e) {
    e.pixels = countAt(j, "pixels");
    e.undefinedPixels = countAt(j, "undefined_pixels");
    // Null statistics: no pixel judged (pixels == 0); read as 0, as summarizePixelErrors leaves them.
    const auto stat = [&](const char* k) { const double v = numberAt(j, k); return std::isfinite(v) ? v : 0.0; };
    e.p50 = stat("p50");
    e.p99 = stat("p99");
    e.max = stat("max");
}

static void to_json(BenchJson& j, const CountSummary& c) {
    j = {{"mean", c.mean}, {"p99", c.p99}, {"max", c.max}, {"group_max_8", c.groupMax8}, {"group_max_32", c.groupMax32}};
}
static void from_json(const BenchJson& j, CountSummary& c) {
    c.counted = j.is_object();
    c.mean = numberAt(j, "mean");
    c.p99 = numberAt(j, "p99");
    c.max = numberAt(j, "max");
    // Sweeps from before the group figures have none: 0 (numberAt), and the Markdown leaves them out.
    c.groupMax8 = numberAt(j, "group_max_8");
    c.groupMax32 = numberAt(j, "group_max_32");
}

static void to_json(BenchJson& j, const ElevationBand& b) {
    j = {{"elevation_deg", {b.loDeg, b.hiDeg}},
         {"pixels", b.errors.pixels},
         {"error_texels", statsJson(b.errors.p50, b.errors.p99, b.errors.max)},
         {"error_px", b.errorsPx}};
}
static void from_json(const BenchJson& j, ElevationBand& b) {
    const BenchJson& deg = j.at("elevation_deg");
    b.loDeg = deg.at(0).get<double>();
    b.hiDeg = deg.at(1).get<double>();
    b.errors.pixels = countAt(j, "pixels");
    const BenchJson& e = objectAt(j, "error_texels");
    b.errors.p50 = numberAt(e, "p50");
    b.errors.p99 = numberAt(e, "p99");
    b.errors.max = numberAt(e, "max");
    if (j.contains("error_px")) b.errorsPx = j["error_px"].get<PixelErrorSummary>();
}

}  // namespace plab

namespace plab::cli {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// [SECTION] sweep definition ---------------------------------------------------------------------
using Setting = BenchSetting;  // measure/measure.h: benchSweep

Json settingJson(const Setting& s) {
    Json j = Json::object();
    for (const auto& [info, value] : s.values) j[info->key] = value;
    return j;
}

// [SECTION] measuring ----------------------------------------------------------------------------
struct Run {
    std::string preset;
    Setting setting;
    float elevationDeg = 0;
    FrameTiming timing;
    double msPerMpix = 0, timeRatio = 0;
    double msPerMpixIqr = 0;  // the frames' IQR in the same unit
    double capFraction = 0;  // pixels whose steps reached the technique's cap (stepCap)
    ErrorSummary errors;
    PixelErrorSummary errorsPx;        // the same in screen pixels (core/screen_error.h)
    SwimSummary swim;                  // swim and flattening per degree (core/swim.h)
    std::vector<ElevationBand> bands;  // --view preset: the errors by each pixel's own elevation
    CountSummary fetches, iterations;  // per covered pixel (measure/measure.h)
    Json samples = Json::array();
};

class Progress {
public:
    explicit Progress(size_t total) : mTotal(total) {}
    void step(const std::string& what) {
        ++mDone;
        const int width = 30, filled = int(width * mDone / std::max<size_t>(mTotal, 1));
        fmt::print(stderr, "\r[{}{}] {}/{} {:<40}", std::string(size_t(filled), '#'),
                   std::string(size_t(width - filled), '.'), mDone, mTotal, what.substr(0, 40));
        if (mDone == mTotal) fmt::print(stderr, "\n");
    }

private:
    size_t mTotal, mDone = 0;
};

// [SECTION] outputs ------------------------------------------------------------------------------
// What the frontier, the Markdown and the plot rank by (--cost): the time ratio to flat measured
// side by side, or the mean texture fetches per pixel the shader counted (the same on any machine).
enum class Cost { Time, Fetches };
// Swim (core/swim.h) is measured at every kSwimStride-th pixel both ways (1024 samples at 512x512).
constexpr int kSwimStride = 16;
// What the frontier, the Markdown and the plot measure error in (--error): texels of the map, or
// screen pixels through each pixel's footprint (core/screen_error.h).
enum class ErrorMeasure { Texels, Pixels };
const char* unitOf(ErrorMeasure m) { return m == ErrorMeasure::Texels ? "texels" : "px"; }
// A run with no pixel to judge in that unit (no B, or every footprint singular) is no evidence of
// accuracy: infinitely far from any budget, never on a frontier.
double p99Of(const Run& r, ErrorMeasure m) {
    const long long judged = m == ErrorMeasure::Texels ? r.errors.pixels : r.errorsPx.pixels;
    if (judged <= 0 && (m == ErrorMeasure::Pixels || r.errors.undefinedPixels > 0))
        return std::numeric_limits<double>::infinity();
    return m == ErrorMeasure::Texels ? r.errors.p99 : r.errorsPx.p99;
}

struct Candidate {
    Setting setting;
    double worstP99 = 0, meanRatio = 0;
    double worstBandP99 = -1;  // --view preset: the worst p99 over its runs' elevation bands (-1: none)
    double meanFetches = 0, meanIterations = 0;  // means over elevations of the per-pixel means
    double meanGroupFetches8 = 0;  // the same of CountSummary::groupMax8 (0: a run without it)
    double cost(Cost c) const { return c == Cost::Time ? meanRatio : meanFetches; }
};

// Each setting's worst per-elevation p99 and mean time ratio and counts, over `preset`'s runs (all
// when empty).
std::vector<Candidate> candidates(const std::vector<Run>& runs, const std::vector<Setting>& settings,
                                  ErrorMeasure measure, const std::string& preset = "") {
    std::vector<Candidate> out;
    for (const Setting& s : settings) {
        Candidate c{s};
        int n = 0;
        bool grouped = true;  // every run has the group figure (a merge may mix older shards)
        for (const Run& r : runs)
            if (r.setting.key() == s.key() && r.setting.kind == s.kind && (preset.empty() || r.preset == preset)) {
                c.worstP99 = std::max(c.worstP99, p99Of(r, measure));
                for (const ElevationBand& b : r.bands) {
                    const long long judged = measure == ErrorMeasure::Texels ? b.errors.pixels : b.errorsPx.pixels;
                    if (judged > 0)
                        c.worstBandP99 = std::max(c.worstBandP99, measure == ErrorMeasure::Texels ? b.errors.p99
                                                                                                   : b.errorsPx.p99);
                }
                c.meanRatio += r.timeRatio;
                c.meanFetches += r.fetches.mean;
                c.meanIterations += r.iterations.mean;
                c.meanGroupFetches8 += r.fetches.groupMax8;
                grouped = grouped && r.fetches.counted && r.fetches.groupMax8 > 0;
                ++n;
            }
        if (n) {
            c.meanRatio /= n;
            c.meanFetches /= n;
            c.meanIterations /= n;
            c.meanGroupFetches8 = grouped ? c.meanGroupFetches8 / n : 0.0;
            out.push_back(c);
        }
    }
    return out;
}


std::array<float, 3> colorOf(TechniqueKind k) {
    static const std::array<float, 3> palette[] = {{0.55f, 0.55f, 0.55f}, {0.89f, 0.10f, 0.11f}, {1.0f, 0.5f, 0.0f},
                                                   {0.60f, 0.31f, 0.64f}, {0.22f, 0.49f, 0.72f}, {0.30f, 0.69f, 0.29f},
                                                   {0.65f, 0.34f, 0.16f}, {0.97f, 0.51f, 0.75f}, {0.0f, 0.6f, 0.6f},
                                                   {0.80f, 0.62f, 0.0f}};
    return palette[size_t(k) % std::size(palette)];
}

// Floor for log axes: p99 = 0 (an exact technique) is drawn at this value and said so.
constexpr double kPlotErrorFloor = 1e-4;

// The frontier by `cost` (FrontierCandidate::timeRatio then holds that cost).
std::vector<FrontierCandidate> frontierOf(const std::vector<Candidate>& cands, Cost cost) {
    std::vector<FrontierCandidate> fc;
    for (const Candidate& c : cands)
        fc.push_back({techniqueName(c.setting.kind), c.setting.key(), c.worstP99, c.cost(cost)});
    return paretoFrontier(fc);
}

const Candidate* findCandidate(const std::vector<Candidate>& cands, const FrontierCandidate& f) {
    for (const Candidate& c : cands)
        if (techniqueName(c.setting.kind) == f.technique && c.setting.key() == f.settingKey) return &c;
    return nullptr;
}

std::string frontierTable(const std::vector<Candidate>& cands, Cost cost, ErrorMeasure measure) {
    std::string md = fmt::format("Frontier by {}.\n\n| technique | setting | p99 error ({}, worst over elevations) | "
                                 "time / flat (mean) | fetches / pixel (mean) | iterations / pixel (mean) |\n"
                                 "|---|---|---:|---:|---:|---:|\n",
                                 cost == Cost::Time ? "time" : "fetches", unitOf(measure));
    for (const auto& f : frontierOf(cands, cost)) {
        const Candidate* c = findCandidate(cands, f);
        md += fmt::format("| {} | {} | {:.3g} | {:.2f} | {:.1f} | {:.1f} |\n", f.technique,
                          f.settingKey.empty() ? "-" : f.settingKey, f.p99, c->meanRatio, c->meanFetches,
                          c->meanIterations);
    }
    return md;
}

// The matched-accuracy summary (issues 6 and 23): at p99 <= 0.5 (texel or px) over every elevation,
// the cheapest setting against the cheapest plain POM that gets there (no footprint limit), both
// as cost ratios and as relief work, the cost beyond flat's, (T - T_flat) / (T_POM - T_flat) (flat
// is 1 in time and 0 in fetches); exact maxmip against plain POM with 32 layers; and the cheapest
// footprint-limited maxmip (maxmip_lod_px > 0) within the target in every elevation band too.
std::string matchedAccuracy(const std::vector<Candidate>& cands, Cost cost, ErrorMeasure measure) {
    const double kTarget = kDefaultErrorBudget.value;  // in the measure's unit: 0.5 texel or 0.5 px
    const Candidate* cheapest = nullptr;
    const Candidate* pom = nullptr;
    const Candidate* pomCap = nullptr;  // plain POM's largest setting, where none meets the target
    const Candidate* pom32 = nullptr;
    const Candidate* maxmip = nullptr;
    const Candidate* maxmipLod = nullptr;
    auto cheaper = [&](const Candidate* best, const Candidate& c) { return !best || c.cost(cost) < best->cost(cost); };
    for (const Candidate& c : cands) {
        // Plain POM: no footprint limit and level-0 reads (filter_reads, swept beside it, is a
        // variant of its own at about twice the time: never the reference).
        const bool plainPom = c.setting.kind == TechniqueKind::Pom && c.setting.value("layers_per_px") <= 0 &&
                              c.setting.value("filter_reads") <= 0;
        const bool within = c.worstP99 <= kTarget;
        if (within && cheaper(cheapest, c)) cheapest = &c;
        if (plainPom && within && cheaper(pom, c)) pom = &c;
        if (plainPom && (!pomCap || c.setting.value("max_steps") > pomCap->setting.value("max_steps"))) pomCap = &c;
        if (plainPom && c.setting.value("max_steps") == 32) pom32 = &c;
        if (c.setting.kind != TechniqueKind::Maxmip || !within) continue;
        if (c.setting.value("maxmip_lod_px") <= 0) {
            if (cheaper(maxmip, c)) maxmip = &c;
        } else if (c.worstBandP99 <= kTarget && cheaper(maxmipLod, c)) {
            maxmipLod = &c;
        }
    }
    auto name = [](const Candidate* c) {
        return c ? fmt::format("{} {} ({:.2f}x flat, {:.1f} fetches/px, p99 {:.3g})", techniqueName(c->setting.kind),
                               c->setting.key(), c->meanRatio, c->meanFetches, c->worstP99)
                 : std::string("none within its cap");
    };
    const char* unit = cost == Cost::Time ? "time" : "fetches";
    const double flatCost = cost == Cost::Time ? 1.0 : 0.0;
    std::string md = fmt::format("- cheapest at p99 <= {} {} (by {}): {}\n- cheapest POM at p99 <= {} {}: {}\n", kTarget,
                                 unitOf(measure), unit, name(cheapest), kTarget, unitOf(measure), name(pom));
    if (cheapest && pom)
        md += fmt::format("- cheapest / tuned POM ({}): {:.2f}x\n", unit, cheapest->cost(cost) / pom->cost(cost));
    const Candidate* pomRef = pom ? pom : pomCap;
    if (cheapest && pomRef && pomRef->cost(cost) > flatCost)
        md += fmt::format("- relief work, cheapest / {} ({}): {:.2f}x\n",
                          pom ? "tuned POM" : fmt::format("POM at its cap ({}, p99 {:.3g})", pomRef->setting.key(),
                                                          pomRef->worstP99),
                          unit, (cheapest->cost(cost) - flatCost) / (pomRef->cost(cost) - flatCost));
    // The fetches of each group of 4 x 2 pixels' slowest too, where the sweep has them: what
    // lock-step shading pays (core/bench_stats.h groupMaxMean).
    const auto groupRatio = [&](const Candidate& c) {
        return c.meanGroupFetches8 > 0 && pom32->meanGroupFetches8 > 0
                   ? fmt::format(", fetches at each 4x2 group's slowest pixel {:.2f}x",
                                 c.meanGroupFetches8 / pom32->meanGroupFetches8)
                   : std::string();
    };
    if (maxmip && pom32)
        md += fmt::format("- maxmip ({}) / POM with 32 steps: time {:.2f}x, fetches {:.2f}x{}\n", maxmip->setting.key(),
                          maxmip->meanRatio / pom32->meanRatio, maxmip->meanFetches / pom32->meanFetches,
                          groupRatio(*maxmip));
    if (pom32)
        md += maxmipLod ? fmt::format("- footprint-limited maxmip ({}{}) / POM with 32 steps: time {:.2f}x, fetches {:.2f}x{}\n",
                                      maxmipLod->setting.key(),
                                      maxmipLod->worstBandP99 >= 0.0
                                          ? fmt::format(", worst elevation band p99 {:.3g}", maxmipLod->worstBandP99)
                                          : std::string(),
                                      maxmipLod->meanRatio / pom32->meanRatio, maxmipLod->meanFetches / pom32->meanFetches,
                                      groupRatio(*maxmipLod))
                        : std::string("- footprint-limited maxmip: none within the target everywhere\n");
    return md;
}

PlotSpec plotOf(const std::vector<Candidate>& cands, Cost cost, ErrorMeasure measure, const Json& machine,
                const std::string& title) {
    const std::vector<FrontierCandidate> frontier = frontierOf(cands, cost);
    PlotSpec plot;
    plot.title = title;
    plot.xLabel = measure == ErrorMeasure::Texels ? "p99 error against the exact hit, texels (worst over elevations)"
                                                  : "p99 error against the exact hit, screen px (worst over elevations)";
    plot.yLabel = cost == Cost::Time ? "time / flat" : "texture fetches / pixel";
    PlotSeries f;
    f.label = "Pareto frontier";
    f.color = {0.72f, 0.72f, 0.72f};
    f.highlight = true;
    for (const auto& c : frontier) f.points.push_back({std::max(c.p99, kPlotErrorFloor), c.timeRatio});
    plot.series.push_back(f);
    for (int k = 0; k < kTechniqueCount; ++k) {
        PlotSeries s;
        s.label = techniqueName(TechniqueKind(k));
        s.color = colorOf(TechniqueKind(k));
        for (const Candidate& c : cands)
            if (int(c.setting.kind) == k) s.points.push_back({std::max(c.worstP99, kPlotErrorFloor), c.cost(cost)});
        // A technique's curve runs from its cheapest setting to its dearest.
        std::sort(s.points.begin(), s.points.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
        if (!s.points.empty()) plot.series.push_back(s);
    }
    plot.notes = {machine["renderer"].get<std::string>().substr(0, 32),
                  fmt::format("{}x{} px, elevations {}..{} deg", machine["resolution"][0].get<int>(),
                              machine["resolution"][1].get<int>(), machine["elevations_deg"].front().get<float>(),
                              machine["elevations_deg"].back().get<float>()),
                  fmt::format("p99 = 0 drawn at {:g}", kPlotErrorFloor)};
    return plot;
}

// Markdown and plots: over all presets run, and per preset when there are several (plots
// <stem>-<preset>.png beside the main one).
void writeReport(const std::vector<Run>& runs, const std::vector<Setting>& settings, const Json& machine, Cost cost,
                 ErrorMeasure measure, const std::string& plotPath, const std::string& markdownPath) {
    std::vector<std::string> presets;
    for (const Run& r : runs)
        if (std::find(presets.begin(), presets.end(), r.preset) == presets.end()) presets.push_back(r.preset);
    const std::vector<Candidate> all = candidates(runs, settings, measure);
    if (!markdownPath.empty()) {
        std::string md = fmt::format("Frontier over {} (worst p99 over presets and elevations):\n\n", fmt::join(presets, ", "));
        md += frontierTable(all, cost, measure) + "\n" + matchedAccuracy(all, cost, measure);
        if (presets.size() > 1)
            for (const auto& p : presets) {
                const std::vector<Candidate> c = candidates(runs, settings, measure, p);
                md += fmt::format("\n### {}\n\n", p) + frontierTable(c, cost, measure) + "\n" + matchedAccuracy(c, cost, measure);
            }
        md += "\nEvery setting (all presets):\n\n| technique | setting | p99 (worst) | time / flat | fetches / pixel | "
              "iterations / pixel | reaches " + fmt::format("{} {}", kDefaultErrorBudget.value, unitOf(measure)) + " |\n|---|---|---:|---:|---:|---:|---|\n";
        for (const Candidate& c : all)
            md += fmt::format("| {} | {} | {:.3g} | {:.2f} | {:.1f} | {:.1f} | {} |\n", techniqueName(c.setting.kind),
                              c.setting.key().empty() ? "-" : c.setting.key(), c.worstP99, c.meanRatio, c.meanFetches,
                              c.meanIterations, c.worstP99 <= kDefaultErrorBudget.value ? "yes" : "no");
        writeFileAtomically(markdownPath, md);
        fmt::print("wrote {}\n", markdownPath);
    }
    if (!plotPath.empty()) {
        writePlot(plotOf(all, cost, measure, machine,
                         fmt::format("Accuracy versus {}, all presets (lower left is better)",
                                     cost == Cost::Time ? "time" : "fetches")),
                  plotPath);
        fmt::print("wrote {}\n", plotPath);
        if (presets.size() > 1)
            for (const auto& p : presets) {
                const fs::path out = fs::path(plotPath).parent_path() /
                                     (fs::path(plotPath).stem().string() + "-" + p + fs::path(plotPath).extension().string());
                const std::vector<Candidate> c = candidates(runs, settings, measure, p);
                writePlot(plotOf(c, cost, measure, machine,
                                 fmt::format("Accuracy versus {}: {}", cost == Cost::Time ? "time" : "fetches", p)),
                          out.string());
                fmt::print("wrote {}\n", out.string());
            }
    }
}

// null statistics where no pixel could be judged (every footprint singular), not a perfect 0.
// [SECTION] the bench JSON's runs: one to_json / from_json pair -------------------------------------
// What `--json` writes for each run and `--replot` reads back: spelt once here (nlohmann's
// conversion functions, found by argument-dependent lookup), so the two cannot drift apart;
// `--replot A --json B` rewrites A's runs unchanged (tests/cli/bench_test.cpp). Non-finite numbers
// are written as null (JSON has no NaN) and read back as NaN; keys a file from before a key existed
// lacks read as their defaults.
// The JSON's format version ("plab_bench"): --merge refuses files of another.
constexpr int kBenchVersion = 1;

Setting settingFromJson(const std::string& technique, const Json& js) {
    const auto kind = techniqueFromName(technique);
    if (!kind) throw std::invalid_argument("unknown technique \"" + technique + "\"");
    Setting s{*kind, {}};
    if (!js.is_object()) throw std::invalid_argument("setting: not an object");
    for (auto it = js.begin(); it != js.end(); ++it) {
        const SettingInfo* info = findSetting(it.key());
        if (!info || !it.value().is_number_integer())
            throw std::invalid_argument(fmt::format("setting \"{}\": not a technique setting", it.key()));
        s.values.emplace_back(info, it.value().get<int>());
    }
    return s;
}

void to_json(Json& j, const Run& r) {
    j = {{"preset", r.preset},
         {"technique", techniqueName(r.setting.kind)},
         {"setting", settingJson(r.setting)},
         {"elevation_deg", r.elevationDeg},
         {"ms_per_mpix", r.msPerMpix},
         {"ms_per_mpix_iqr", r.msPerMpixIqr},
         {"time_ratio_to_flat", r.timeRatio},
         {"error_texels", statsJson(r.errors.p50, r.errors.p99, r.errors.max)},
         {"error_px", r.errorsPx},
         {"swim", {{"texels_per_deg", {{"p50", r.swim.swimP50}, {"p99", r.swim.swimP99}}},
                   {"px_per_deg", {{"p50", r.swim.swimPxP50}, {"p99", r.swim.swimPxP99}}},
                   {"samples", r.swim.samples},
                   {"samples_px", r.swim.samplesPx}}},
         {"flattening", {{"texels_per_deg", {{"p50", r.swim.flatteningP50}, {"p99", r.swim.flatteningP99}}},
                         {"px_per_deg", {{"p50", r.swim.flatteningPxP50}, {"p99", r.swim.flatteningPxP99}}}}},
         {"miss_fraction", r.errors.missFraction},
         {"overshoot_fraction", r.errors.overshootFraction},
         {"undershoot_fraction", r.errors.undershootFraction},
         {"pixels", r.errors.pixels},
         {"undefined_pixels", r.errors.undefinedPixels},
         {"cap_fraction", r.capFraction},
         {"bands", r.bands},
         {"samples", r.samples}};
    // Only where the frame counted them (Renderer::setCountCost), as --replot reads them.
    if (r.fetches.counted) j["fetches_per_pixel"] = r.fetches;
    if (r.iterations.counted) j["iterations_per_pixel"] = r.iterations;
}

void from_json(const Json& j, Run& r) {
    r.setting = settingFromJson(j.at("technique").get<std::string>(), objectAt(j, "setting"));
    r.preset = j.at("preset").get<std::string>();
    r.elevationDeg = float(numberAt(j, "elevation_deg"));
    r.msPerMpix = numberAt(j, "ms_per_mpix");
    r.msPerMpixIqr = numberAt(j, "ms_per_mpix_iqr");
    r.timeRatio = numberAt(j, "time_ratio_to_flat");
    const Json& e = objectAt(j, "error_texels");
    r.errors.p50 = numberAt(e, "p50");
    r.errors.p99 = numberAt(e, "p99");
    r.errors.max = numberAt(e, "max");
    r.errors.missFraction = numberAt(j, "miss_fraction");
    r.errors.overshootFraction = numberAt(j, "overshoot_fraction");
    r.errors.undershootFraction = numberAt(j, "undershoot_fraction");
    r.errors.pixels = countAt(j, "pixels");
    r.errors.undefinedPixels = countAt(j, "undefined_pixels");
    if (j.contains("error_px")) r.errorsPx = j["error_px"].get<PixelErrorSummary>();
    const Json& swim = objectAt(j, "swim");
    const Json& flat = objectAt(j, "flattening");
    r.swim.swimP50 = numberAt(objectAt(swim, "texels_per_deg"), "p50");
    r.swim.swimP99 = numberAt(objectAt(swim, "texels_per_deg"), "p99");
    r.swim.swimPxP50 = numberAt(objectAt(swim, "px_per_deg"), "p50");
    r.swim.swimPxP99 = numberAt(objectAt(swim, "px_per_deg"), "p99");
    r.swim.samples = countAt(swim, "samples");
    r.swim.samplesPx = countAt(swim, "samples_px");
    r.swim.flatteningP50 = numberAt(objectAt(flat, "texels_per_deg"), "p50");
    r.swim.flatteningP99 = numberAt(objectAt(flat, "texels_per_deg"), "p99");
    r.swim.flatteningPxP50 = numberAt(objectAt(flat, "px_per_deg"), "p50");
    r.swim.flatteningPxP99 = numberAt(objectAt(flat, "px_per_deg"), "p99");
    r.capFraction = numberAt(j, "cap_fraction");
    r.bands = j.contains("bands") ? j["bands"].get<std::vector<ElevationBand>>() : std::vector<ElevationBand>{};
    r.samples = j.contains("samples") ? j["samples"] : Json::array();
    r.fetches = j.contains("fetches_per_pixel") ? j["fetches_per_pixel"].get<CountSummary>() : CountSummary{};
    r.iterations = j.contains("iterations_per_pixel") ? j["iterations_per_pixel"].get<CountSummary>() : CountSummary{};
}

void writeOutputs(const std::vector<Run>& runs, const std::vector<Setting>& settings, const Json& machine, Cost cost,
                  ErrorMeasure measure, const std::string& jsonPath, const std::string& plotPath,
                  const std::string& markdownPath) {
    const std::vector<Candidate> cands = candidates(runs, settings, ErrorMeasure::Texels);
    const std::vector<Candidate> candsPx = candidates(runs, settings, ErrorMeasure::Pixels);
    const std::vector<FrontierCandidate> frontier = frontierOf(cands, Cost::Time);

    if (!jsonPath.empty()) {
        Json j;
        j["plab_bench"] = kBenchVersion;
        j["machine"] = machine;
        // The sweep itself (what --merge compares), also for a shard that got no preset.
        Json js = Json::array();
        for (const Setting& s : settings)
            js.push_back({{"technique", techniqueName(s.kind)}, {"setting", settingJson(s)}});
        j["settings"] = js;
        j["runs"] = runs;  // to_json(Run) above
        Json jf = Json::array();
        for (const auto& f : frontier) {
            const Candidate* c = findCandidate(cands, f);
            jf.push_back({{"technique", f.technique}, {"setting", settingJson(c->setting)}, {"error_texels", {{"p99", f.p99}}},
                          {"time_ratio_to_flat", f.timeRatio}, {"fetches_per_pixel", c->meanFetches}});
        }
        j["frontier"] = jf;
        // The same frontier ranked by the portable cost.
        Json jff = Json::array();
        for (const auto& f : frontierOf(cands, Cost::Fetches)) {
            const Candidate* c = findCandidate(cands, f);
            jff.push_back({{"technique", f.technique}, {"setting", settingJson(c->setting)},
                           {"error_texels", {{"p99", f.p99}}}, {"time_ratio_to_flat", c->meanRatio},
                           {"fetches_per_pixel", c->meanFetches}});
        }
        j["frontier_by_fetches"] = jff;
        // The frontier by time with error in screen pixels (core/screen_error.h).
        Json jfp = Json::array();
        for (const auto& f : frontierOf(candsPx, Cost::Time)) {
            const Candidate* c = findCandidate(candsPx, f);
            jfp.push_back({{"technique", f.technique}, {"setting", settingJson(c->setting)}, {"error_px", {{"p99", f.p99}}},
                           {"time_ratio_to_flat", c->meanRatio}, {"fetches_per_pixel", c->meanFetches}});
        }
        j["frontier_px"] = jfp;
        writeFileAtomically(jsonPath, j.dump(1) + "\n");
        fmt::print("wrote {}\n", jsonPath);
    }

    writeReport(runs, settings, machine, cost, measure, plotPath, markdownPath);

    const std::vector<Candidate>& shown = measure == ErrorMeasure::Texels ? cands : candsPx;
    fmt::print("frontier by {} (p99 {}, worst over elevations; time / flat and fetches / pixel, means):\n",
               cost == Cost::Time ? "time" : "fetches", unitOf(measure));
    for (const auto& f : frontierOf(shown, cost)) {
        const Candidate* c = findCandidate(shown, f);
        fmt::print("  {:<15} {:<28} p99 {:>9.4g}  time {:>6.2f}x  fetches {:>7.1f}\n", f.technique, f.settingKey, f.p99,
                   c->meanRatio, c->meanFetches);
    }
}

// [SECTION] command ------------------------------------------------------------------------------
struct BenchOptions {
    std::vector<std::string> presets;
    bool quick = false;
    std::string json, plot, markdown;
    SizeOption size;
    std::string replot;  // a previous --json: rewrite --plot / --markdown from it, measuring nothing
    int frames = 0;
    Cost cost = Cost::Time;
    ErrorMeasure error = ErrorMeasure::Texels;
    std::string view = "plane";  // --view plane|preset
    std::vector<std::string> techniques;  // --techniques: only these (flat always runs: the time reference)
    ShardOption shard{0, 0};               // --shard I/N: only these presets (cli/common.h inShard)
    std::vector<std::string> merge;        // --merge A.json B.json ...: the shards' files, merged
};

Json readBenchJson(const std::string& path, const char* option) {
    std::ifstream in(path);
    if (!in) throw UsageError(fmt::format("{} {}: cannot read", option, path));
    Json j;
    try {
        j = Json::parse(in);
    } catch (const std::exception& e) {
        throw UsageError(fmt::format("{} {}: {}", option, path, e.what()));
    }
    if (!j.is_object() || !j.contains("plab_bench") || !j.contains("runs") || !j.contains("machine"))
        throw UsageError(fmt::format("{} {}: not a plab bench JSON file", option, path));
    return j;
}

// --merge: the runs of several shards (--shard I/N of one sweep, perhaps on several machines) as
// one run's outputs. Errors and fetch counts are the shards' own, so they equal an unsharded run's;
// each time ratio was measured against flat on its shard's machine, and "machine"."shards" says
// which machine measured which presets. Files of another bench version, size, view, elevations or
// sweep are refused, naming the file and what differs.
int mergeBench(const BenchOptions& o) {
    if (o.json.empty() && o.plot.empty() && o.markdown.empty())
        throw UsageError("--merge: nothing to write (give --json, --plot or --markdown)");
    if (!o.presets.empty() || !o.replot.empty() || o.shard.second > 0)
        throw UsageError("--merge: takes no presets, --replot or --shard (it measures nothing)");
    std::vector<Run> runs;
    std::vector<Setting> settings;
    Json first, shards = Json::array();
    for (const std::string& path : o.merge) {
        if (!o.json.empty()) {
            std::error_code ec;
            if (fs::equivalent(o.json, path, ec))
                throw UsageError(fmt::format("--json {}: the same file as a --merge input; name another", o.json));
        }
        const Json j = readBenchJson(path, "--merge");
        if (first.is_null()) {
            first = j;
            try {
                for (const Json& s : j.value("settings", Json::array()))
                    settings.push_back(settingFromJson(s.at("technique").get<std::string>(), s.at("setting")));
            } catch (const std::exception& e) {
                throw UsageError(fmt::format("--merge {}: /settings: {}", path, e.what()));
            }
        } else {
            const auto same = [&](const Json& a, const Json& b, const std::string& what) {
                if (a != b)
                    throw UsageError(fmt::format("--merge {}: {} {} differs from {}'s {}", path, what, b.dump(),
                                                 o.merge.front(), a.dump()));
            };
            same(first["plab_bench"], j["plab_bench"], "bench version");
            for (const char* key : {"resolution", "view", "elevations_deg", "azimuth_deg", "frames"})
                same(first["machine"].value(key, Json()), j["machine"].value(key, Json()), key);
            same(first.value("settings", Json()), j.value("settings", Json()), "sweep (settings)");
        }
        Json presets = Json::array();
        const Json& jr = j["runs"];
        for (size_t i = 0; i < jr.size(); ++i) {
            try {
                runs.push_back(jr[i].get<Run>());
            } catch (const std::exception& e) {
                throw UsageError(fmt::format("--merge {}: /runs/{}: {}", path, i, e.what()));
            }
            if (std::find(presets.begin(), presets.end(), Json(runs.back().preset)) == presets.end())
                presets.push_back(runs.back().preset);
        }
        shards.push_back({{"file", path}, {"machine", j["machine"]}, {"presets", presets}});
    }
    // Shards of one sweep (--shard I/N) merge only as the whole set: the same N, each I once.
    std::map<int, std::string> shardFiles;
    int shardCount = 0;
    for (const Json& s : shards) {
        const Json& m = s["machine"];
        const std::string file = s["file"].get<std::string>();
        if (!m.contains("shard")) {
            if (shards.size() > 1)
                throw UsageError(fmt::format("--merge {}: not a shard (bench --shard I/N); only shards merge", file));
            continue;
        }
        const int i = m["shard"].at(0).get<int>(), n = m["shard"].at(1).get<int>();
        if (shardCount == 0) shardCount = n;
        if (n != shardCount)
            throw UsageError(fmt::format("--merge {}: shard {}/{} is of another split than {}'s (of {})", file, i, n,
                                         o.merge.front(), shardCount));
        if (!shardFiles.emplace(i, file).second)
            throw UsageError(fmt::format("--merge {}: shard {}/{} is also {}", file, i, n, shardFiles[i]));
    }
    for (int i = 1; shardCount > 0 && i <= shardCount; ++i)
        if (!shardFiles.count(i))
            throw UsageError(fmt::format("--merge: shard {}/{} is missing", i, shardCount));
    Json machine = first["machine"];
    machine.erase("shard");
    machine["shards"] = shards;
    writeOutputs(runs, settings, machine, o.cost, o.error, o.json, o.plot, o.markdown);
    return kExitOk;
}

// Reads back what writeOutputs wrote (--replot).
int replotBench(const BenchOptions& o) {
    std::error_code ec;
    if (!o.json.empty() && fs::equivalent(o.json, o.replot, ec))
        throw UsageError(fmt::format("--json {}: the same file as --replot; name another", o.json));
    std::ifstream in(o.replot);
    if (!in) throw UsageError(fmt::format("--replot {}: cannot read", o.replot));
    Json j;
    try {
        j = Json::parse(in);
    } catch (const std::exception& e) {
        throw UsageError(fmt::format("--replot {}: {}", o.replot, e.what()));
    }
    if (!j.contains("plab_bench") || !j.contains("runs") || !j.contains("machine"))
        throw UsageError(fmt::format("--replot {}: not a plab bench JSON file", o.replot));
    std::vector<Run> runs;
    std::vector<Setting> settings;
    const Json& jr = j["runs"];
    if (!jr.is_array()) throw UsageError(fmt::format("--replot {}: /runs is not an array", o.replot));
    for (size_t i = 0; i < jr.size(); ++i) {
        Run run;
        try {
            run = jr[i].get<Run>();  // from_json(Run) above
        } catch (const std::exception& e) {
            throw UsageError(fmt::format("--replot {}: /runs/{}: {}", o.replot, i, e.what()));
        }
        if (o.error == ErrorMeasure::Pixels && !jr[i].contains("error_px"))
            throw UsageError(fmt::format("--replot {}: --error px needs a bench JSON with error_px (written since "
                                         "issue 23); this one has texels only", o.replot));
        const Setting& s = run.setting;
        if (std::none_of(settings.begin(), settings.end(),
                         [&](const Setting& x) { return x.kind == s.kind && x.key() == s.key(); }))
            settings.push_back(s);
        runs.push_back(std::move(run));
    }
    if (!o.json.empty()) {  // the runs written back as read, the frontiers drawn from them again
        writeOutputs(runs, settings, j["machine"], o.cost, o.error, o.json, o.plot, o.markdown);
        return kExitOk;
    }
    writeReport(runs, settings, j["machine"], o.cost, o.error, o.plot, o.markdown);
    return kExitOk;
}

std::vector<std::string> benchPresets() {
    const fs::path dir = fs::is_directory("presets/bench") ? fs::path("presets/bench")
                                                            : fs::path(PLAB_SOURCE_DIR) / "presets" / "bench";
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw UsageError(fmt::format("{}: no bench presets", dir.string()));
    return files;
}

int runBench(const BenchOptions& o, const GlobalOptions& global) {
    if (!o.merge.empty()) return mergeBench(o);
    if (!o.replot.empty()) return replotBench(o);
    checkShard(o.shard);
    std::vector<std::string> paths;
    for (const std::string& p : o.presets.empty() ? benchPresets() : o.presets)
        if (inShard(p, o.shard)) paths.push_back(p);
    std::vector<LoadedScene> scenes;
    for (const auto& p : paths) scenes.push_back(loadScene(p));
    const glm::ivec2 size = !given(o.size) ? (o.quick ? glm::ivec2(64, 64) : glm::ivec2(512, 512)) : sizeOf(o.size);
    const int frames = o.frames > 0 ? o.frames : (o.quick ? 3 : 9);
    const int warmup = o.quick ? 1 : 2;
    std::vector<Setting> settings = benchSweep(o.quick);
    if (!o.techniques.empty()) {
        std::vector<TechniqueKind> kinds{TechniqueKind::Flat};
        for (const std::string& name : o.techniques) {
            const auto kind = techniqueFromName(name);
            if (!kind) throw UsageError(fmt::format("--techniques: unknown technique \"{}\"", name));
            kinds.push_back(*kind);
        }
        std::erase_if(settings, [&](const Setting& s) { return std::find(kinds.begin(), kinds.end(), s.kind) == kinds.end(); });
    }
    // --view preset: each preset's own camera (perspective, per-pixel E and footprint) at one
    // "elevation", the camera's; else the orthographic plane views at the bench's elevations.
    const bool presetView = o.view == "preset";
    const std::vector<float> elevs = presetView ? std::vector<float>{std::numeric_limits<float>::quiet_NaN()}
                                                : benchElevations(o.quick);

    Headless gl(global);
    Json machine = {{"renderer", gl.renderer.rendererName()},
                    {"cpus", std::thread::hardware_concurrency()},
                    {"timing", {frameClockName(frameClockOf(gl.renderer))}},
                    {"gl", glBackendName(global.gl)},
                    {"resolution", {size.x, size.y}},
                    {"frames", frames},
                    {"warmup_frames", warmup},
                    {"elevations_deg", presetView ? Json::array() : Json(elevs)},
                    {"azimuth_deg", kBenchAzimuthDeg},
                    {"view", presetView ? "preset" : "plane"}};
    if (o.shard.second > 0) machine["shard"] = {o.shard.first, o.shard.second};  // --merge checks the set
    if (presetView) machine["elevation_bands_deg"] = Json::array({{60, 40}, {40, 20}, {20, 10}, {10, 3}});
    Progress progress(scenes.size() * elevs.size() * settings.size());
    std::vector<Run> runs;
    for (size_t si = 0; si < scenes.size(); ++si) {
        const LoadedScene& scene = scenes[si];
        const std::string name = fs::path(paths[si]).stem().string();
        const ExactHitSolver solver(scene.heightMap, scene.preset.wrap);
        const TechniqueSettings base = scene.preset.technique.sanitized();
        for (float el : elevs) {
            ExactHits exact(solver, base.heightScale, base.referencePlane);  // per pixel, from the first pass (flat)
            std::optional<Preset> flatView;  // the reference each later setting is timed against
            bool first = true;
            for (const Setting& s : settings) {
                Preset view = presetView ? scene.preset : benchView(scene.preset, el, size);
                if (presetView) {
                    view.renderSize = !given(o.size) && !o.quick ? scene.preset.renderSize : size;
                    view.effects = {};  // unlit, as the plane views: the bench times the technique
                }
                const float elevation = presetView ? scene.preset.camera.elevationDeg : el;
                view.technique = s.apply(base);
                if (first) gl.renderer.setScene(view, scene.heightMap, scene.albedo, scene.normalMap);
                else gl.renderer.setView(view);
                first = false;
                Run run;
                run.preset = name;
                run.setting = s;
                run.elevationDeg = elevation;
                const bool isFlat = s.kind == TechniqueKind::Flat;
                run.timing = timeFrames(gl.renderer, view, isFlat || !flatView ? nullptr : &*flatView, warmup, frames);
                if (isFlat) flatView = view;
                const RenderTargets t = countedReadback(gl.renderer);
                const Accuracy a = measureAccuracy(t, exact, {scene.heightMap.width(), scene.heightMap.height()},
                                                   stepCap(view.technique), true);
                // A few pixels spelled out, so the numbers can be checked with `plab probe`.
                for (const PixelError& e : a.samples) {
                    Json sample = {{"pixel", {e.pixel.x, e.pixel.y}}, {"to", {e.To.x, e.To.y}},
                                   {"eye", {e.E.x, e.E.y, e.E.z}}, {"uv", {e.uv.x, e.uv.y}},
                                   {"error_texels", e.errorTexels}};
                    sample["error_px"] = e.errorPx ? Json(*e.errorPx) : Json(nullptr);  // null: singular footprint
                    sample["fetches"] = e.fetches;
                    sample["iterations"] = e.iterations;
                    // What the footprint limits read (dFdx(To), dFdy(To)): `plab probe --footprint`.
                    sample["footprint"] = {e.footprint.x, e.footprint.y, e.footprint.z, e.footprint.w};
                    run.samples.push_back(std::move(sample));
                }
                run.errors = a.errors;
                run.errorsPx = a.errorsPx;
                run.swim = measureSwim(t, view.technique, scene.heightMap, scene.preset.wrap, solver, kSwimStride);
                if (presetView)
                    run.bands = accuracyByElevation(t, exact, {scene.heightMap.width(), scene.heightMap.height()},
                                                    {{60, 40}, {40, 20}, {20, 10}, {10, 3}});
                run.capFraction = a.capFraction;
                run.fetches = a.fetches;
                run.iterations = a.iterations;
                const long long covered = a.coveredPixels;
                run.msPerMpix = covered ? run.timing.medianMs / (double(covered) / 1e6) : 0.0;
                run.msPerMpixIqr = run.timing.medianMs > 0 ? run.msPerMpix * run.timing.iqrMs / run.timing.medianMs : 0.0;
                run.timeRatio = isFlat ? 1.0 : flatView ? run.timing.ratioToReference : 0.0;
                runs.push_back(std::move(run));
                progress.step(fmt::format("{} {} @{}deg", name, s.label(), el));
            }
        }
    }
    writeOutputs(runs, settings, machine, o.cost, o.error, o.json, o.plot, o.markdown);
    return kExitOk;
}

}  // namespace

void registerBench(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<BenchOptions>();
    CLI::App* sub = app.add_subcommand("bench", "The accuracy-versus-time sweep of every technique");
    sub->add_option("presets", opts->presets, "Presets (default: presets/bench/*.json)");
    sub->add_flag("--quick", opts->quick, "A small sweep for CI (64x64, 3 elevations, the table's quick settings: two for steep and pom, one for the others)");
    sub->add_option("--json", opts->json, "Write the runs and frontier as JSON");
    sub->add_option("--plot", opts->plot, "Write the accuracy-versus-time plot as PNG");
    sub->add_option("--markdown", opts->markdown, "Write the frontier and settings tables as Markdown");
    addSizeOption(sub, "--size", opts->size, "Resolution (default 512x512; --quick 64x64)");
    sub->add_option("--replot", opts->replot, "Rewrite --plot/--markdown (and --json, to another file) from a previous --json, measuring nothing");
    sub->add_option("--frames", opts->frames, "Timed frames per run (default 9; --quick 3)")->check(CLI::Range(1, 1000));
    sub->add_option("--cost", opts->cost,
                    "What the frontier, Markdown and plot rank by: time (ratio to flat, side by side) or fetches "
                    "(texture reads per pixel, counted in the shader; the same on every machine)")
        ->transform(CLI::CheckedTransformer(std::map<std::string, Cost>{{"time", Cost::Time}, {"fetches", Cost::Fetches}}));
    sub->add_option("--error", opts->error,
                    "What the frontier, Markdown and plot measure error in: texels (of the map) or px (screen pixels, "
                    "|J^-1 duv| through each pixel's footprint); the JSON has both")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, ErrorMeasure>{{"texels", ErrorMeasure::Texels}, {"px", ErrorMeasure::Pixels}}));
    sub->add_option("--view", opts->view,
                    "plane: the preset's map on a plane seen orthographically at the bench's elevations (default); "
                    "preset: the preset's own camera and mesh, per-pixel E and footprint, with the errors also by "
                    "the pixels' own elevation (60-40, 40-20, 20-10, 10-3 degrees)")
        ->check(CLI::IsMember({"plane", "preset"}));
    sub->add_option("--techniques", opts->techniques,
                    "Sweep only these techniques, comma-separated (flat always runs: it is the time reference)")
        ->delimiter(',');
    addShardOption(sub, opts->shard);
    sub->add_option("--merge", opts->merge,
                    "Merge the --json files of a sharded sweep (--shard I/N) into one run's --json/--plot/--markdown, "
                    "measuring nothing")
        ->expected(1, 1000);
    sub->callback([opts, &global, &exitCode] { exitCode = runBench(*opts, global); });
}

}  // namespace plab::cli
