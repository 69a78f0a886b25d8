// The editor's panes (ui/layout.h): the geometry, and the layout file's text both ways.
// [SECTION] panes   [SECTION] geometry   [SECTION] the layout file
#include "ui/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "ui/math_view.h"

namespace plab::ui {

// [SECTION] panes --------------------------------------------------------------------------------
const PaneInfo& paneInfo(Pane pane) { return kPaneTable[size_t(pane)]; }

namespace {
// MathView's flag for a pane, const or not (nullptr for the log).
template <typename View>
auto flagOf(View& view, Pane pane) -> decltype(&view.showEye) {
    switch (pane) {
        case Pane::Eye: return &view.showEye;
        case Pane::Stats: return &view.showStats;
        case Pane::Accuracy: return &view.showAccuracy;
        case Pane::Variants: return &view.showVariants;
        case Pane::ShaderEditor: return &view.showShaderEditor;
        case Pane::Section: return &view.showSection;
        case Pane::Log: return nullptr;
    }
    return nullptr;
}
}  // namespace

bool* paneOpenFlag(MathView& view, Pane pane) { return flagOf(view, pane); }

std::array<bool, kPaneCount> openPanes(const MathView& view, bool logShown) {
    std::array<bool, kPaneCount> open{};
    for (const PaneInfo& p : kPaneTable) {
        const bool* flag = flagOf(view, p.pane);
        open[size_t(p.pane)] = flag ? *flag : logShown;
    }
    return open;
}

// [SECTION] geometry -----------------------------------------------------------------------------
namespace {

constexpr float kViewportRoom = 120.0f;  // the viewport's column and rows keep at least this

bool anyOpen(const std::array<bool, kPaneCount>& open, PaneWhere where) {
    for (const PaneInfo& p : kPaneTable)
        if (p.where == where && open[size_t(p.pane)]) return true;
    return false;
}

float clampSize(float wanted, float most) {
    most = std::max(most, 1.0f);
    return std::clamp(wanted, std::min(kPaneSizeMin, most), most);
}

// The open panes of `where` share `box` by weight, stacked down (side) or side by side (bottom).
void share(PaneBoxes& b, const std::array<bool, kPaneCount>& open, PaneWhere where, Box box) {
    float total = 0.0f;
    for (const PaneInfo& p : kPaneTable)
        if (p.where == where && open[size_t(p.pane)]) total += p.weight;
    const bool down = where == PaneWhere::Side;
    const float length = down ? box.h : box.w;
    float at = 0.0f, weightSoFar = 0.0f;
    for (const PaneInfo& p : kPaneTable) {
        if (p.where != where || !open[size_t(p.pane)]) continue;
        weightSoFar += p.weight;
        const float end = std::round(length * weightSoFar / total);
        b.panes[size_t(p.pane)] = down ? Box{box.x, box.y + at, box.w, end - at} : Box{box.x + at, box.y, end - at, box.h};
        at = end;
    }
}

}  // namespace

PaneBoxes layOut(const PaneLayout& layout, const std::array<bool, kPaneCount>& open, float displayW, float displayH,
                 float top) {
    PaneBoxes b;
    const float s = kSplitterWidth;
    const float height = std::max(displayH - top, 1.0f);
    b.controlsWidth = std::round(std::max(1.0f, std::min(layout.controlsWidth, displayW * 0.5f)));
    b.controls = {0.0f, top, b.controlsWidth, height};
    b.controlsSplitter = Box{b.controlsWidth, top, s, height};
    const float x0 = b.controlsWidth + s;
    b.scene = {x0, top, std::max(displayW - x0, 1.0f), height};

    const bool side = anyOpen(open, PaneWhere::Side), bottom = anyOpen(open, PaneWhere::Bottom);
    float right = displayW;
    if (side) {
        b.sideWidth = std::round(clampSize(layout.sideWidth, displayW - x0 - s - kViewportRoom));
        right = displayW - b.sideWidth - s;
        b.sideSplitter = Box{right, top, s, height};
        share(b, open, PaneWhere::Side, {displayW - b.sideWidth, top, b.sideWidth, height});
    }
    const float columnW = std::max(right - x0, 1.0f);
    float freeH = height;
    if (bottom) {
        b.bottomHeight = std::round(clampSize(layout.bottomHeight, height - s - kViewportRoom));
        freeH = std::max(height - b.bottomHeight - s, 1.0f);
        b.bottomSplitter = Box{x0, top + freeH, columnW, s};
        share(b, open, PaneWhere::Bottom, {x0, top + freeH + s, columnW, b.bottomHeight});
    }
    if (!side && !bottom) {
        b.viewport = b.scene;
        return b;
    }
    // The scene area's aspect, fitted into the room left and centred there.
    const float aspect = b.scene.w / b.scene.h;
    const float w = std::max(std::floor(std::min(columnW, freeH * aspect)), 1.0f);
    const float h = std::max(std::floor(std::min(freeH, w / aspect)), 1.0f);
    b.viewport = {x0 + std::floor((columnW - w) * 0.5f), top + std::floor((freeH - h) * 0.5f), w, h};
    return b;
}

bool beginPaneWindow(const char* title, bool* open, const Box& box) {
    ImGui::SetNextWindowPos(ImVec2(box.x, box.y));
    ImGui::SetNextWindowSize(ImVec2(box.w, box.h));
    return ImGui::Begin(title, open,
                        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                            ImGuiWindowFlags_NoSavedSettings);
}

// [SECTION] the layout file ----------------------------------------------------------------------
namespace {

constexpr int kLayoutVersion = 1;

struct SizeKey {
    const char* key;
    float PaneLayout::*field;
};
constexpr SizeKey kSizeKeys[] = {
    {"controls_width", &PaneLayout::controlsWidth},
    {"side_width", &PaneLayout::sideWidth},
    {"bottom_height", &PaneLayout::bottomHeight},
};

// A JSON Pointer token (RFC 6901): '~' and '/' escaped.
std::string pointerToken(const std::string& key) {
    std::string t;
    for (char c : key) t += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return t;
}

std::string rememberedPaneNames() {
    std::string s;
    for (const PaneInfo& p : kPaneTable)
        if (p.pane != Pane::Log) s += (s.empty() ? "" : ", ") + std::string(p.name);
    return s;
}

}  // namespace

std::string layoutToJson(const PaneLayout& layout, const MathView& view) {
    nlohmann::ordered_json j;
    j["plab_layout"] = kLayoutVersion;
    for (const SizeKey& k : kSizeKeys) j[k.key] = std::round(layout.*k.field);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    const std::array<bool, kPaneCount> open = openPanes(view, false);
    for (const PaneInfo& p : kPaneTable)
        if (p.pane != Pane::Log && open[size_t(p.pane)]) names.push_back(p.name);
    j["open"] = names;
    return j.dump(2) + "\n";
}

void layoutFromJson(const std::string& text, const std::string& file, PaneLayout& layout, MathView& view) {
    auto fail = [&](const std::string& path, const std::string& what) {
        throw LayoutError(fmt::format("{}: {}: {}", file, path, what));
    };
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw LayoutError(fmt::format("{}: not JSON: {}", file, e.what()));
    }
    if (!j.is_object()) fail("/", "expected an object");
    const auto version = j.find("plab_layout");
    if (version == j.end()) fail("/plab_layout", "missing: not a plab layout file");
    if (!version->is_number_integer()) fail("/plab_layout", "expected an integer");
    if (version->get<long long>() > kLayoutVersion)
        fail("/plab_layout", fmt::format("version {} is newer than this plab reads ({})", version->get<long long>(),
                                         kLayoutVersion));
    if (version->get<long long>() != kLayoutVersion)
        fail("/plab_layout", fmt::format("unknown version {}", version->get<long long>()));

    PaneLayout read;
    std::array<bool, kPaneCount> open{};
    for (const auto& [key, value] : j.items()) {
        const std::string path = "/" + pointerToken(key);
        if (key == "plab_layout") continue;
        const auto size = std::find_if(std::begin(kSizeKeys), std::end(kSizeKeys),
                                       [&](const SizeKey& k) { return key == k.key; });
        if (size != std::end(kSizeKeys)) {
            if (!value.is_number()) fail(path, "expected a number");
            const double v = value.get<double>();
            if (!(v >= kPaneSizeMin && v <= kPaneSizeMax))
                fail(path, fmt::format("{} is outside [{}, {}]", v, kPaneSizeMin, kPaneSizeMax));
            read.*size->field = float(v);
        } else if (key == "open") {
            if (!value.is_array()) fail(path, "expected an array of pane names");
            for (size_t i = 0; i < value.size(); ++i) {
                const std::string at = path + "/" + std::to_string(i);
                if (!value[i].is_string()) fail(at, "expected a pane name");
                const std::string name = value[i].get<std::string>();
                const auto p = std::find_if(kPaneTable.begin(), kPaneTable.end(),
                                            [&](const PaneInfo& info) { return info.pane != Pane::Log && name == info.name; });
                if (p == kPaneTable.end())
                    fail(at, fmt::format("unknown pane \"{}\" (known: {})", name, rememberedPaneNames()));
                open[size_t(p->pane)] = true;
            }
        } else {
            fail(path, "unknown key");
        }
    }
    layout = read;
    for (const PaneInfo& p : kPaneTable)
        if (bool* flag = paneOpenFlag(view, p.pane)) *flag = open[size_t(p.pane)];
}

std::optional<std::string> layoutFilePath() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg && xdg[0] == '/') return std::string(xdg) + "/plab/layout.json";  // relative: ignored (XDG spec)
    const char* home = std::getenv("HOME");
    if (home && *home) return std::string(home) + "/.config/plab/layout.json";
    return std::nullopt;
}

}  // namespace plab::ui
