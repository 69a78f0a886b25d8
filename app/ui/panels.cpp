// Dear ImGui panels of the editor. Sliders are bounded by core/limits.h (the preset reader's and
// the core's ranges) and clamp typed-in values too (ImGuiSliderFlags_AlwaysClamp); the technique's
// come from the technique table (core/technique_table.h).
// [SECTION] widgets   [SECTION] controls   [SECTION] dialogs   [SECTION] layout, viewport mouse
#include "ui/panels.h"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <array>
#include <optional>

#include <glm/common.hpp>
#include <imgui.h>

#include "core/camera.h"
#include "core/effects.h"
#include "core/generators.h"
#include "core/limits.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "io/mesh_io.h"
#include "ui/variants_panel.h"

namespace plab::ui {

// [SECTION] widgets ------------------------------------------------------------------------------
namespace {

constexpr ImGuiSliderFlags kClamp = ImGuiSliderFlags_AlwaysClamp;

bool sliderFloat(const char* label, float& value, const ParamRange& range, bool logarithmic = false,
                 const char* format = "%.3f") {
    float v = value;
    const ImGuiSliderFlags flags = kClamp | (logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
    if (!ImGui::SliderFloat(label, &v, float(range.min), float(range.max), format, flags)) return false;
    value = float(range.clamp(v, value));
    return true;
}

bool sliderInt(const char* label, int& value, const ParamRange& range, bool logarithmic = false) {
    int v = value;
    const ImGuiSliderFlags flags = kClamp | (logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
    if (!ImGui::SliderInt(label, &v, int(range.min), int(range.max), "%d", flags)) return false;
    value = int(range.clamp(v, value));
    return true;
}

bool dragFloats(const char* label, float* values, int n, float speed, const ParamRange& range) {
    float v[3] = {};
    std::copy_n(values, n, v);
    const float lo = float(range.min), hi = float(range.max);
    const bool changed = n == 2 ? ImGui::DragFloat2(label, v, speed, lo, hi, "%.3f", kClamp)
                                : ImGui::DragFloat3(label, v, speed, lo, hi, "%.3f", kClamp);
    if (!changed) return false;
    for (int i = 0; i < n; ++i) values[i] = float(range.clamp(v[i], values[i]));
    return true;
}

template <typename T, typename NameOf>
bool combo(const char* label, T& value, int count, NameOf nameOf) {
    bool changed = false;
    if (ImGui::BeginCombo(label, nameOf(value))) {
        for (int i = 0; i < count; ++i) {
            const T option = T(i);
            if (ImGui::Selectable(nameOf(option), option == value) && option != value) {
                value = option;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

// [SECTION] controls -----------------------------------------------------------------------------
// One widget per setting of the technique table (core/technique_table.h) that the current technique
// reads, and the relief's (s, r) always: lighting, the exact hit and the heat maps read them
// whatever the technique. A structure's parameter (the distance volume's layers) is taken when
// typed in and entered, and rebuilds the structure (a scene change), not at every drag step.
Changes techniqueControls(TechniqueSettings& t) {
    Changes c;
    c.view |= combo("Technique", t.kind, kTechniqueCount, techniqueName);
    const TechniqueInfo* info = findTechnique(t.kind);
    for (const SettingInfo& s : techniqueSettings()) {
        if (s.role != SettingRole::Relief && !(info && info->reads(s))) continue;
        switch (s.type) {
            case SettingType::Float:
                c.view |= sliderFloat(s.label, t.*s.floatField, s.range, s.logarithmic, s.format);
                break;
            case SettingType::Int:
                if (s.role == SettingRole::Structure) {
                    int& field = t.*s.intField;
                    int v = field;
                    if (ImGui::InputInt(s.label, &v, 0, 0, ImGuiInputTextFlags_EnterReturnsTrue)) {
                        v = int(s.range.clamp(v, field));
                        if (v != field) {
                            field = v;
                            c.scene = true;
                        }
                    }
                } else {
                    c.view |= sliderInt(s.label, t.*s.intField, s.range, s.logarithmic);
                }
                break;
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %s", s.key, s.doc);
    }
    return c;
}

// A path field and a button that sets `file` (absolute; relative paths are taken from the working
// directory). The editor loads it and, if it cannot, says why and keeps the previous maps.
static bool fileChooser(const char* label, const char* id, std::optional<std::string>& file) {
    static std::map<std::string, std::array<char, 1024>> buffers;  // per field, kept across frames
    auto& buf = buffers[id];
    ImGui::PushID(id);
    ImGui::InputTextWithHint("##path", label, buf.data(), buf.size());
    ImGui::SameLine();
    const bool use = ImGui::Button("Use file") && buf[0] != '\0';
    ImGui::PopID();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: 8/16-bit PNG or EXR, read through OpenImageIO", label);
    if (!use) return false;
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(buf.data(), ec);
    file = ec ? std::string(buf.data()) : abs.string();
    return true;
}

bool heightMapControls(HeightMapSource& h) {
    bool changed = false;
    if (h.file) {
        ImGui::TextWrapped("File: %s", std::filesystem::path(*h.file).filename().string().c_str());
        if (ImGui::Button("Use a generator instead")) {
            h.file.reset();
            changed = true;
        }
        return changed;
    }
    GeneratorSpec& g = h.generator;
    if (ImGui::BeginCombo("Generator", g.name.c_str())) {
        for (const GeneratorInfo& info : generators())
            if (ImGui::Selectable(info.name, g.name == info.name) && g.name != info.name) {
                g.name = info.name;
                g.params.clear();  // keys differ between generators; missing = default
                changed = true;
            }
        ImGui::EndCombo();
    }
    const GeneratorInfo* info = findGenerator(g.name);
    if (!info) return changed;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", info->doc);
    changed |= sliderInt("Map width", g.width, kMapSizeRange, true);
    changed |= sliderInt("Map height", g.height, kMapSizeRange, true);
    for (const GeneratorParamInfo& p : info->params) {
        auto it = g.params.find(p.key);
        double v = it != g.params.end() ? it->second : p.defaultValue;
        const char* format = p.integer ? "%.0f" : "%.3f";
        if (ImGui::SliderScalar(p.key, ImGuiDataType_Double, &v, &p.min, &p.max, format, kClamp)) {
            v = std::clamp(p.integer ? std::round(v) : v, p.min, p.max);
            g.params[p.key] = v;
            changed = true;
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.doc);
    }
    if (ImGui::Button("Defaults")) {
        g.params.clear();
        changed = true;
    }
    changed |= fileChooser("height map file (PNG, EXR)", "hm", h.file);
    return changed;
}

bool albedoControls(AlbedoSource& a) {
    if (a.file) {
        ImGui::TextWrapped("Albedo file: %s", std::filesystem::path(*a.file).filename().string().c_str());
        if (!ImGui::Button("Derive from the height map")) return false;
        a.file.reset();
        a.generator = kAlbedoGenerators[0];  // derived
        return true;
    }
    bool changed = fileChooser("albedo file (PNG, EXR)", "albedo", a.file);
    if (changed) return true;
    const int kinds = int(std::size(kAlbedoGenerators));
    int kind = int(std::find(std::begin(kAlbedoGenerators), std::end(kAlbedoGenerators), a.generator) -
                   std::begin(kAlbedoGenerators));
    if (kind >= kinds) kind = 0;
    if (ImGui::Combo("Albedo", &kind, kAlbedoGenerators, kinds)) {
        a.generator = kAlbedoGenerators[kind];
        changed = true;
    }
    if (kind == 1 /* constant */) changed |= ImGui::ColorEdit3("Albedo colour", &a.color.x);
    return changed;
}

// A mesh file typed (or pasted) and loaded here, through io (the same reader as presets: errors
// are its one line); the camera frames it as a preset without a camera position would.
bool meshFileControls(Preset& p) {
    static char path[1024] = "";    // ImGui text buffer: one mesh panel per process
    static std::string lastError;
    bool changed = false;
    if (p.mesh.file) {
        ImGui::TextWrapped("Mesh file: %s", p.mesh.file->c_str());
        if (ImGui::Button("Use a built-in mesh")) {
            p.mesh.file.reset();
            p.mesh.fileMesh.reset();
            changed = true;
        }
    }
    ImGui::InputText("Mesh file (.gltf .glb .obj .fbx)", path, sizeof(path));
    if (ImGui::Button("Open mesh file") && path[0]) {
        try {
            auto mesh = std::make_shared<const Mesh>(loadMeshFile(path));
            p.mesh.file = std::string(path);
            p.mesh.fileMesh = mesh;
            const MeshBounds b = meshBounds(*mesh);
            frameBounds(p.camera, b.lo, b.hi);
            lastError.clear();
            changed = true;
        } catch (const MeshFileError& e) {
            lastError = e.what();
        }
    }
    if (!lastError.empty()) ImGui::TextWrapped("%s", lastError.c_str());
    return changed;
}

// The normal map lighting reads (decoded at load, so a convention change reloads the maps).
bool normalMapControls(std::optional<NormalMapSource>& n) {
    if (!n) {
        std::optional<std::string> file;
        if (!fileChooser("normal map file (tangent space)", "normal", file)) return false;
        n = NormalMapSource{*file, NormalConvention::OpenGl};
        return true;
    }
    ImGui::TextWrapped("Normal map: %s", std::filesystem::path(n->file).filename().string().c_str());
    bool changed = combo("Green", n->convention, 2, [](NormalConvention c) {
        return c == NormalConvention::OpenGl ? "up (opengl)" : "down (directx)";
    });
    if (ImGui::Button("Remove normal map")) {
        n.reset();
        changed = true;
    }
    return changed;
}

// A folder, an image of a set or a base name ("maps/rock"): the editor finds the set
// (io/texture_set.h) and says what it found in the status line.
void textureSetChooser(EditorState& state) {
    static std::array<char, 1024> buf{};
    ImGui::PushID("texture_set");
    ImGui::InputTextWithHint("##set", "texture set: folder or base name", buf.data(), buf.size());
    ImGui::SameLine();
    if (ImGui::Button("Find set") && buf[0] != '\0') state.requests.textureSet = std::string(buf.data());
    ImGui::PopID();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("height _height/_disp/_depth, normal _normal/_norm/_nrm, albedo _albedo/_basecolor/_diffuse "
                          "or the plain name; drop a folder or an image on the window too");
}

Changes meshControls(Preset& p) {
    Changes c;
    c.scene |= combo("Wrap", p.wrap, 2, wrapName);
    c.scene |= meshFileControls(p);
    if (!p.mesh.file) c.scene |= combo("Mesh", p.mesh.kind, 2, meshName);
    c.scene |= dragFloats("UV scale", &p.mesh.uvScale.x, 2, 0.01f, kUvScaleRange);
    c.scene |= dragFloats("UV offset", &p.mesh.uvOffset.x, 2, 0.01f, kUvOffsetRange);
    if (!p.mesh.file && p.mesh.kind == MeshKind::Sphere) c.scene |= sliderInt("Segments", p.mesh.segments, kSegmentsRange, true);
    return c;
}

bool lightControls(Preset& p) {
    bool changed = false;
    // The same request logic as the Variants panel's checkbox (ui/variants_panel.h).
    const std::string lightingName = effectName(Effect::Lighting);
    bool lighting = effectRequested(p, lightingName);
    if (ImGui::Checkbox("Lighting effect", &lighting)) changed |= setEffectRequested(p, lightingName, lighting);
    bool hasLight = p.light.has_value();
    if (ImGui::Checkbox("Light", &hasLight)) {
        p.light = hasLight ? std::optional<Light>(Light{}) : std::nullopt;
        changed = true;
    }
    if (!p.light) return changed;
    Light& l = *p.light;
    glm::vec3 d = l.direction;
    if (ImGui::SliderFloat3("Light direction", &d.x, -1.0f, 1.0f, "%.2f", kClamp) && d != glm::vec3(0.0f)) {
        l.direction = d;  // a zero direction is refused by the preset reader: keep the last one
        changed = true;
    }
    changed |= ImGui::ColorEdit3("Light colour", &l.color.x);
    changed |= sliderFloat("Intensity", l.intensity, kIntensityRange, true);
    changed |= sliderFloat("Ambient", l.ambient, kUnitRange);
    return changed;
}

bool cameraControls(EditorState& state) {
    Camera& c = state.preset.camera;
    bool changed = sliderFloat("Azimuth", c.azimuthDeg, kAzimuthRange, false, "%.1f deg");
    changed |= sliderFloat("Elevation", c.elevationDeg, kElevationRange, false, "%.1f deg");
    changed |= sliderFloat("Distance", c.distance, kDistanceRange, true);
    changed |= dragFloats("Target", &c.target.x, 3, 0.01f, ParamRange{"target", -1e6, 1e6});
    int projection = int(c.projection);
    if (ImGui::Combo("Projection", &projection, kProjectionNames, int(std::size(kProjectionNames)))) {
        c.projection = Projection(projection);
        changed = true;
    }
    if (c.projection == Projection::Perspective)
        changed |= sliderFloat("FOV", c.fovDeg, kFovRange, false, "%.1f deg");
    else
        changed |= sliderFloat("Ortho height", c.orthoHeight, kOrthoHeightRange, true);
    changed |= ImGui::ColorEdit3("Background", &state.preset.background.x);
    if (ImGui::Button("Reset view (Home)")) {
        c = state.homeCamera;
        changed = true;
    }
    return changed;
}

}  // namespace

Changes drawControls(EditorState& state) {
    Changes c;
    Preset& p = state.preset;
    if (ImGui::CollapsingHeader("Technique", ImGuiTreeNodeFlags_DefaultOpen)) c |= techniqueControls(p.technique);
    if (ImGui::CollapsingHeader("Height map", ImGuiTreeNodeFlags_DefaultOpen)) {
        c.maps |= heightMapControls(p.heightMap);
        c.maps |= albedoControls(p.albedo);
        c.maps |= normalMapControls(p.normalMap);
        textureSetChooser(state);
    }
    if (ImGui::CollapsingHeader("Mesh and wrap")) c |= meshControls(p);
    if (ImGui::CollapsingHeader("Light")) c.view |= lightControls(p);
    if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) c.view |= cameraControls(state);
    if (ImGui::CollapsingHeader("Shaders", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Button("Reload shaders (F5)")) state.requests.reload = true;
        ImGui::SameLine();
        if (state.shaders.ok)
            ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1.0f), "ok (%d reloads)", state.shaders.reloads);
        else
            ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "build failed: stale");
    }
    return c;
}

std::vector<std::string> listPresets(const std::string& directory) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(directory, ec))
        if (entry.path().extension() == ".json") names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// [SECTION] dialogs ------------------------------------------------------------------------------
namespace {

void copyPath(char (&buffer)[1024], const std::string& text) {
    std::snprintf(buffer, sizeof buffer, "%s", text.c_str());
}

void browserWindow(EditorState& state, BrowserState& b) {
    if (!b.open) return;
    ImGui::SetNextWindowSize(ImVec2(460, 380), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Open preset", &b.open)) {
        ImGui::End();
        return;
    }
    ImGui::InputText("Path", b.path, sizeof b.path);
    std::filesystem::path typed(b.path);
    const std::string dir = std::filesystem::is_directory(typed) ? typed.string() : typed.parent_path().string();
    if (dir != b.directory) {
        b.directory = dir;
        b.entries = listPresets(dir.empty() ? "." : dir);
    }
    ImGui::BeginChild("files", ImVec2(0, -ImGui::GetFrameHeightWithSpacing()), true);
    for (const auto& name : b.entries) {
        const std::string full = (std::filesystem::path(b.directory) / name).string();
        if (ImGui::Selectable(name.c_str(), full == b.path, ImGuiSelectableFlags_AllowDoubleClick)) {
            copyPath(b.path, full);
            if (ImGui::IsMouseDoubleClicked(0)) {
                state.requests.open = full;
                b.open = false;
            }
        }
    }
    ImGui::EndChild();
    if (ImGui::Button("Open")) {
        state.requests.open = std::string(b.path);
        b.open = false;
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) b.open = false;
    ImGui::End();
}

void saveAsWindow(EditorState& state, PanelState& panels) {
    if (!panels.saveAsOpen) return;
    ImGui::SetNextWindowSize(ImVec2(460, 0), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Save preset as", &panels.saveAsOpen)) {
        ImGui::InputText("Path", panels.saveAsPath, sizeof panels.saveAsPath);
        if (ImGui::Button("Save")) {
            state.requests.saveAs = std::string(panels.saveAsPath);
            panels.saveAsOpen = false;
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) panels.saveAsOpen = false;
    }
    ImGui::End();
}

// Asks about unsaved preset and shader edits together; "Save and quit" saves both and stays when
// either save fails.
void quitDialog(EditorState& state, ShaderEditor& shader) {
    if (state.showQuitDialog) {
        ImGui::OpenPopup("Unsaved changes");
        state.showQuitDialog = false;
    }
    if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    if (state.dirty)
        ImGui::Text("%s has unsaved changes.", state.presetPath.empty() ? "The preset" : state.presetPath.c_str());
    if (shader.doc.dirty())
        ImGui::Text("The shader %s has unsaved edits.", shaderLabel(shader.doc.path(), shader.shaderDir).c_str());
    if (ImGui::Button("Save and quit")) {
        const bool shaderSaved = !shader.doc.dirty() || shader.save();
        if (shaderSaved) {
            state.requests.save = state.dirty;
            state.requests.quitNow = true;
        }
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Quit without saving")) {
        state.requests.quitNow = true;
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
}

void menuBar(EditorState& state, PanelState& panels) {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("Open...", "Ctrl+O")) {
            panels.browser.open = true;
            copyPath(panels.browser.path, state.presetPath);
        }
        if (ImGui::BeginMenu("Open recent", !state.recent.empty())) {
            for (const auto& path : state.recent)
                if (ImGui::MenuItem(path.c_str())) state.requests.open = path;
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Save", "Ctrl+S")) state.requests.save = true;
        if (ImGui::MenuItem("Save as...")) {
            panels.saveAsOpen = true;
            copyPath(panels.saveAsPath, state.presetPath);
        }
        if (ImGui::MenuItem("Screenshot", "F12")) state.requests.screenshot = true;
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) state.requests.quit = true;
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Shaders")) {
        if (ImGui::MenuItem("Reload", "F5")) state.requests.reload = true;
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        mathViewMenu(panels.math);
        ImGui::EndMenu();
    }
    ImGui::TextDisabled("%s", state.statusLine.c_str());
    ImGui::EndMainMenuBar();
}

void shaderLog(const EditorState& state, const Box& pane) {
    beginPaneWindow("Shader log", nullptr, pane);
    for (const LogMessage& m : state.shaders.messages) {
        const ImVec4 colour = m.severity == "error" ? ImVec4(1.0f, 0.45f, 0.45f, 1.0f) : ImVec4(1.0f, 0.85f, 0.4f, 1.0f);
        ImGui::PushStyleColor(ImGuiCol_Text, colour);
        ImGui::TextWrapped("%s", formatLogMessage(m).c_str());
        ImGui::PopStyleColor();
    }
    ImGui::End();
}

// [SECTION] layout, viewport mouse -----------------------------------------------------------------
// A splitter: an invisible button over the gap between two panes; dragging it sets `size` to what
// is on screen (`shown`) plus the drag (`sign` -1 where dragging right or down shrinks the pane).
void splitter(const char* id, const std::optional<Box>& box, bool acrossX, float shown, float sign, float& size) {
    if (!box) return;
    ImGui::SetNextWindowPos(ImVec2(box->x, box->y));
    ImGui::SetNextWindowSize(ImVec2(box->w, box->h));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0.0f, 0.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1.0f, 1.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
    ImGui::Begin(id, nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                     ImGuiWindowFlags_NoBringToFrontOnFocus);
    ImGui::InvisibleButton("##drag", ImVec2(box->w, box->h));
    const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();
    if (active || hovered) ImGui::SetMouseCursor(acrossX ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
    const ImU32 colour = ImGui::GetColorU32(active    ? ImGuiCol_SeparatorActive
                                            : hovered ? ImGuiCol_SeparatorHovered
                                                      : ImGuiCol_Separator);
    const float mid = acrossX ? box->x + box->w * 0.5f : box->y + box->h * 0.5f;
    ImGui::GetWindowDrawList()->AddRectFilled(acrossX ? ImVec2(mid - 1.0f, box->y) : ImVec2(box->x, mid - 1.0f),
                                              acrossX ? ImVec2(mid + 1.0f, box->y + box->h) : ImVec2(box->x + box->w, mid + 1.0f),
                                              colour);
    if (active) {
        const ImVec2 d = ImGui::GetIO().MouseDelta;
        const float delta = acrossX ? d.x : d.y;
        if (delta != 0.0f) size = std::clamp(shown + sign * delta, kPaneSizeMin, kPaneSizeMax);
    }
    ImGui::End();
    ImGui::PopStyleVar(3);
}

Changes viewportMouse(EditorState& state, PanelState& panels, ImVec2 pos, ImVec2 size) {
    ImGuiIO& io = ImGui::GetIO();
    int& dragButton = panels.dragButton;
    Changes c;
    const bool hovered = !io.WantCaptureMouse && io.MousePos.x >= pos.x && io.MousePos.y >= pos.y &&
                         io.MousePos.x < pos.x + size.x && io.MousePos.y < pos.y + size.y;
    const ImVec2 scale = io.DisplayFramebufferScale;
    std::optional<glm::ivec2> pixel;
    if (hovered)
        pixel = glm::ivec2(int((io.MousePos.x - pos.x) * scale.x), int((io.MousePos.y - pos.y) * scale.y));
    panels.math.hovered = pixel;
    for (int b = 0; b < 3 && dragButton < 0; ++b)
        if (hovered && ImGui::IsMouseClicked(b)) {
            dragButton = b;
            panels.dragDistance = 0.0f;
        }
    const glm::vec2 delta(io.MouseDelta.x, io.MouseDelta.y);
    if (dragButton >= 0) panels.dragDistance += std::abs(delta.x) + std::abs(delta.y);
    if (dragButton >= 0 && !io.MouseDown[dragButton]) {
        if (dragButton == 0 && panels.dragDistance < 3.0f && pixel) panels.math.pinned = pixel;  // a click pins
        dragButton = -1;
    }
    const glm::ivec2 viewport(int(size.x), int(size.y));
    if (dragButton >= 0 && delta != glm::vec2(0.0f)) {
        if (dragButton == 0)
            orbitCamera(state.preset.camera, delta, viewport);
        else
            panCamera(state.preset.camera, delta, viewport);
        c.view = true;
    }
    if (hovered && io.MouseWheel != 0.0f) {
        zoomCamera(state.preset.camera, io.MouseWheel);
        c.view = true;
    }
    return c;
}

}  // namespace

Changes drawEditor(EditorState& state, PanelState& panels) {
    ImGuiIO& io = ImGui::GetIO();
    menuBar(state, panels);
    const float top = ImGui::GetFrameHeight();  // the main menu bar
    const ImVec2 display = io.DisplaySize;
    const bool log = !state.shaders.messages.empty();
    panels.boxes = layOut(panels.layout, openPanes(panels.math, log), display.x, display.y, top);
    const PaneBoxes& b = panels.boxes;

    beginPaneWindow("Controls", nullptr, b.controls);
    ImGui::PushItemWidth(-120.0f);
    Changes c = drawControls(state);
    ImGui::PopItemWidth();
    ImGui::End();
    splitter("##controls_splitter", b.controlsSplitter, true, b.controlsWidth, 1.0f, panels.layout.controlsWidth);
    splitter("##side_splitter", b.sideSplitter, true, b.sideWidth, -1.0f, panels.layout.sideWidth);
    splitter("##bottom_splitter", b.bottomSplitter, false, b.bottomHeight, -1.0f, panels.layout.bottomHeight);

    const ImVec2 viewPos(b.viewport.x, b.viewport.y);
    const ImVec2 viewSize(b.viewport.w, b.viewport.h);
    if (const auto& pane = b.panes[size_t(Pane::Log)]) shaderLog(state, *pane);

    if (state.shaders.stale()) {
        ImDrawList* fg = ImGui::GetForegroundDrawList();
        const ImU32 red = IM_COL32(230, 60, 60, 255);
        fg->AddRect(viewPos, ImVec2(viewPos.x + viewSize.x, viewPos.y + viewSize.y), red, 0.0f, 0, 4.0f);
        fg->AddText(ImVec2(viewPos.x + 10, viewPos.y + 8), red, "STALE: the shaders do not build; last good program shown");
    }
    browserWindow(state, panels.browser);
    saveAsWindow(state, panels);
    quitDialog(state, panels.shaderEditor);
    if (const auto& pane = b.panes[size_t(Pane::Variants)]) c.view |= drawVariantsPanel(state, panels.math.showVariants, *pane);
    c |= viewportMouse(state, panels, viewPos, viewSize);
    panels.viewPosUi = {viewPos.x, viewPos.y};
    panels.viewSizeUi = {viewSize.x, viewSize.y};

    const ImVec2 scale = io.DisplayFramebufferScale;
    state.viewportPos = glm::ivec2(int(std::lround(viewPos.x * scale.x)), int(std::lround(viewPos.y * scale.y)));
    state.viewportSize = glm::max(glm::ivec2(int(std::lround(viewSize.x * scale.x)), int(std::lround(viewSize.y * scale.y))),
                                  glm::ivec2(1));
    return c;
}

void drawMathPanels(EditorState& state, PanelState& panels) {
    drawMathView(panels.math, state, panels.viewPosUi, panels.viewSizeUi, panels.boxes);
    const auto& pane = panels.boxes.panes[size_t(Pane::ShaderEditor)];
    bool notLaidOut = false;  // opened after the layout of this frame: drawn from the next one
    drawShaderEditor(panels.shaderEditor, pane ? panels.math.showShaderEditor : notLaidOut, pane.value_or(Box{}));
}

Changes applyShortcuts(EditorState& state, PanelState& panels, const ShortcutKeys& keys) {
    const ImGuiIO& io = ImGui::GetIO();
    auto pressed = [](int key) { return key >= 0 && ImGui::IsKeyPressed(key, false); };
    auto ctrl = [&](int key) { return io.KeyCtrl && !io.WantTextInput && pressed(key); };
    Changes c;
    if (pressed(keys.reload) || ctrl(keys.reloadAlt)) state.requests.reload = true;
    if (pressed(keys.screenshot)) state.requests.screenshot = true;
    if (ctrl(keys.save) && !panels.shaderEditor.focused) state.requests.save = true;  // else the shader's
    if (ctrl(keys.quit)) state.requests.quit = true;
    // Ctrl+Z undoes, Ctrl+Shift+Z (or Ctrl+Y) redoes: every change to the document, while a text
    // field or the shader editor does not have the keys (they have their own).
    if (ctrl(keys.undo) && !panels.shaderEditor.focused) {
        if (io.KeyShift ? redoLast(state, &c) : undoLast(state, &c)) state.statusLine = io.KeyShift ? "redone" : "undone";
    }
    if (ctrl(keys.redo) && !panels.shaderEditor.focused && redoLast(state, &c)) state.statusLine = "redone";
    if (ctrl(keys.open)) {
        panels.browser.open = true;
        copyPath(panels.browser.path, state.presetPath);
    }
    if (!io.WantTextInput && pressed(keys.resetView)) {
        state.preset.camera = state.homeCamera;
        c.view = true;
    }
    return c;
}

}  // namespace plab::ui
