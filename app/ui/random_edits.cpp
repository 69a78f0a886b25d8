// Random edits as the controls make them (ui/random_edits.h).
#include "ui/random_edits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "core/effects.h"
#include "core/generators.h"
#include "core/limits.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "ui/variants_panel.h"

namespace plab::ui {

RandomEditor::RandomEditor(uint32_t seed, int maxMapSize) : mRng(seed), mMaxMapSize(std::max(16, maxMapSize)) {}

double RandomEditor::uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(mRng); }
int RandomEditor::integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(mRng); }
double RandomEditor::logUniform(double lo, double hi) {
    return std::exp(uniform(std::log(std::max(lo, 1e-9)), std::log(hi)));
}

Changes RandomEditor::apply(EditorState& state) {
    Preset& p = state.preset;
    TechniqueSettings& t = p.technique;
    Changes c;
    const int kind = integer(0, 99);
    if (kind < 10) {  // the technique combo
        t.kind = TechniqueKind(integer(0, kTechniqueCount - 1));
        mLast = std::string("technique = ") + techniqueName(t.kind);
        c.view = true;
    } else if (kind < 40) {  // the technique's sliders: any setting of the table, within its range
        const auto all = techniqueSettings();
        const SettingInfo& info = all[size_t(integer(0, int(all.size()) - 1))];
        double v;
        if (info.role == SettingRole::Structure)  // structure size: kept small, as the map sizes are
            v = integer(int(info.range.min), std::min(int(info.range.max), 64));
        else if (info.role == SettingRole::Relief && info.range.min == 0.0 && integer(0, 9) == 0)
            v = 0.0;  // the slider's left end: no relief
        else if (info.logarithmic)
            v = logUniform(std::max(info.range.min, info.integer() ? 1.0 : 1e-4), info.range.max);
        else
            v = uniform(info.range.min, info.range.max);
        info.set(t, info.range.clamp(info.integer() ? std::round(v) : v, v));
        mLast = std::string("technique.") + info.key + " = " + std::to_string(info.get(t));
        c.view = true;
    } else if (kind < 50) {  // the Variants panel's checkboxes
        const std::vector<std::string_view>& toggles = effectNames();  // the effects, then the debug views
        const std::string name(toggles[size_t(integer(0, int(toggles.size()) - 1))]);
        const bool on = !effectRequested(p, name);
        setEffectRequested(p, name, on);
        mLast = "effect " + name + (on ? " on" : " off");
        c.view = true;
    } else if (kind < 63) {  // the height map's generator and its sliders
        GeneratorSpec& g = p.heightMap.generator;
        p.heightMap.file.reset();
        const std::vector<GeneratorInfo>& all = generators();
        const int what = integer(0, 9);
        if (what == 0 || !findGenerator(g.name)) {
            g.name = all[size_t(integer(0, int(all.size()) - 1))].name;
            g.params.clear();
            mLast = "generator = " + g.name;
        } else if (what == 1) {
            g.width = integer(16, mMaxMapSize);
            g.height = integer(16, mMaxMapSize);
            mLast = "map size = " + std::to_string(g.width) + "x" + std::to_string(g.height);
        } else if (const GeneratorInfo* info = findGenerator(g.name); info && !info->params.empty()) {
            const GeneratorParamInfo& param = info->params[size_t(integer(0, int(info->params.size()) - 1))];
            double v = uniform(param.min, param.max);
            if (param.integer) v = std::round(v);
            g.params[param.key] = std::clamp(v, param.min, param.max);
            mLast = "generator " + g.name + "." + param.key + " = " + std::to_string(g.params[param.key]);
        } else {
            mLast = "generator " + g.name + " defaults";
            g.params.clear();
        }
        g.width = std::min(g.width, mMaxMapSize);
        g.height = std::min(g.height, mMaxMapSize);
        c.maps = true;
    } else if (kind < 68) {  // mesh and wrap
        switch (integer(0, 3)) {
            case 0: p.wrap = p.wrap == Wrap::Repeat ? Wrap::Clamp : Wrap::Repeat; mLast = "wrap toggled"; break;
            case 1:
                p.mesh.kind = p.mesh.kind == MeshKind::Plane ? MeshKind::Sphere : MeshKind::Plane;
                mLast = "mesh toggled";
                break;
            case 2:
                p.mesh.uvScale = glm::vec2(float(logUniform(1e-3, 64.0)), float(logUniform(1e-3, 64.0)));
                mLast = "uv scale";
                break;
            default:
                p.mesh.segments = integer(int(kSegmentsRange.min), 96);
                mLast = "segments = " + std::to_string(p.mesh.segments);
                break;
        }
        c.scene = true;
    } else if (kind < 73) {  // the light
        if (integer(0, 4) == 0) {
            p.light = p.light ? std::nullopt : std::optional<Light>(Light{});
            mLast = p.light ? "light on" : "light off";
        } else if (p.light) {
            glm::vec3 d(float(uniform(-1, 1)), float(uniform(-1, 1)), float(uniform(-1, 1)));
            if (d != glm::vec3(0.0f)) p.light->direction = d;  // as the slider: zero is refused
            p.light->intensity = float(uniform(0.0, 4.0));
            mLast = "light direction";
        }
        c.view = true;
    } else {  // the camera: orbit and zoom (the viewport's mouse), and the camera sliders
        Camera& cam = p.camera;
        switch (integer(0, 5)) {
            case 0:
            case 1:
                orbitCamera(cam, {float(uniform(-400, 400)), float(uniform(-400, 400))}, {1280, 720});
                mLast = "orbit";
                break;
            case 2: zoomCamera(cam, float(uniform(-10, 10))); mLast = "zoom"; break;
            case 3:
                cam.elevationDeg = float(uniform(kElevationRange.min, kElevationRange.max));
                mLast = "elevation = " + std::to_string(cam.elevationDeg);
                break;
            case 4:
                cam.projection = cam.projection == Projection::Perspective ? Projection::Orthographic
                                                                            : Projection::Perspective;
                mLast = "projection toggled";
                break;
            default:
                cam.fovDeg = float(uniform(kFovRange.min, kFovRange.max));
                mLast = "fov = " + std::to_string(cam.fovDeg);
                break;
        }
        c.view = true;
    }
    return c;
}

}  // namespace plab::ui
