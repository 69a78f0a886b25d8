// In-app shader editing (ui/shader_editor.h): the document (buffer, base, conflict), atomic
// saves, build markers, and the ImGui panel with its line gutter.
// [SECTION] files   [SECTION] document   [SECTION] markers   [SECTION] panel state
// [SECTION] panel drawing
#include "ui/shader_editor.h"

#include "io/atomic_file.h"

#include <imgui.h>
#include <imgui_internal.h>  // SetNextWindowScroll: scroll a child in the frame that asks
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

namespace plab::ui {
namespace fs = std::filesystem;

// [SECTION] files --------------------------------------------------------------------------------
namespace {

std::optional<std::string> readWholeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::stringstream s;
    s << in.rdbuf();
    if (in.bad()) return std::nullopt;
    return s.str();
}

}  // namespace

std::string writeFileAtomic(const std::string& path, const std::string& text) {
    try {
        writeFileAtomically(path, text);
        return "";
    } catch (const WriteError& e) {
        return e.what();
    }
}
const char* diskEventName(DiskEvent e) {
    switch (e) {
        case DiskEvent::None:
            return "unchanged";
        case DiskEvent::SameAsBuffer:
            return "same as the buffer";
        case DiskEvent::Followed:
            return "buffer follows the disk";
        case DiskEvent::KeptBuffer:
            return "unsaved edits kept";
        case DiskEvent::Unreadable:
            return "unreadable, buffer kept";
    }
    return "?";
}

// [SECTION] document -----------------------------------------------------------------------------
std::string ShaderDocument::open(const std::string& path) {
    std::optional<std::string> text = readWholeFile(path);
    if (!text) return "cannot read " + path;
    mPath = path;
    mText = mBase = std::move(*text);
    mConflict.reset();
    return "";
}

std::string ShaderDocument::save() {
    if (!isOpen()) return "no file open";
    std::string error = writeFileAtomic(mPath, mText);
    if (!error.empty()) return error;
    mBase = mText;
    mConflict.reset();
    return "";
}

DiskEvent ShaderDocument::diskChanged() {
    if (!isOpen()) return DiskEvent::None;
    std::optional<std::string> disk = readWholeFile(mPath);
    if (!disk) return DiskEvent::Unreadable;
    if (*disk == mBase) {  // a touch, or the disk went back to what the buffer is based on
        mConflict.reset();
        return DiskEvent::None;
    }
    if (*disk == mText) {  // our own save, or the same edit made elsewhere
        mBase = std::move(*disk);
        mConflict.reset();
        return DiskEvent::SameAsBuffer;
    }
    if (!dirty()) {
        mText = mBase = std::move(*disk);
        mConflict.reset();
        return DiskEvent::Followed;
    }
    mConflict = std::move(*disk);
    return DiskEvent::KeptBuffer;
}

void ShaderDocument::reloadFromDisk() {
    if (!mConflict) return;
    mText = mBase = std::move(*mConflict);
    mConflict.reset();
}

void ShaderDocument::keepMine() {
    if (!mConflict) return;
    mBase = std::move(*mConflict);  // what is on disk now; the buffer stays dirty against it
    mConflict.reset();
}

int ShaderDocument::appendLine(const std::string& line) {
    if (!mText.empty() && mText.back() != '\n') mText += '\n';
    const int number = lineCount(mText);
    mText += line;
    mText += '\n';
    return number;
}

int lineCount(const std::string& text) {
    return int(std::count(text.begin(), text.end(), '\n')) + 1;
}

size_t lineStartOffset(const std::string& text, int line) {
    size_t offset = 0;
    for (int l = 1; l < line; ++l) {
        const size_t nl = text.find('\n', offset);
        if (nl == std::string::npos) return offset;
        offset = nl + 1;
    }
    return offset;
}

int lineOfOffset(const std::string& text, size_t offset) {
    offset = std::min(offset, text.size());
    return int(std::count(text.begin(), text.begin() + ptrdiff_t(offset), '\n')) + 1;
}

// [SECTION] markers ------------------------------------------------------------------------------
namespace {

fs::path normalised(const fs::path& p) {
    std::error_code ec;
    fs::path out = fs::weakly_canonical(p, ec);
    return ec ? p.lexically_normal() : out;
}

}  // namespace

std::vector<ShaderMarker> markersFor(const std::vector<LogMessage>& messages, const std::string& shaderDir,
                                     const std::string& path) {
    std::vector<ShaderMarker> out;
    if (path.empty()) return out;
    const fs::path target = normalised(path);
    for (const LogMessage& m : messages) {
        if (m.file.empty() || m.line <= 0) continue;
        const fs::path file(m.file);
        if (normalised(file.is_absolute() ? file : fs::path(shaderDir) / file) != target) continue;
        out.push_back({m.line, m.severity != "warning", m.text});
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const ShaderMarker& a, const ShaderMarker& b) { return a.line < b.line; });
    return out;
}

std::string shaderLabel(const std::string& path, const std::string& shaderDir) {
    if (shaderDir.empty()) return path;
    const fs::path rel = normalised(path).lexically_relative(normalised(shaderDir));
    if (rel.empty() || *rel.begin() == "..") return path;
    return rel.generic_string();
}

std::string matchShaderFile(const std::string& name, const std::vector<std::string>& files,
                            const std::string& shaderDir) {
    const fs::path given(name);
    const std::vector<fs::path> candidates =
        given.is_absolute() ? std::vector<fs::path>{given}
                            : std::vector<fs::path>{fs::path(shaderDir) / given, fs::absolute(given)};
    for (const fs::path& c : candidates) {
        const fs::path want = normalised(c);
        for (const std::string& f : files)
            if (normalised(f) == want) return f;
    }
    return "";
}

// [SECTION] panel state --------------------------------------------------------------------------
bool ShaderEditor::openFile(const std::string& path) {
    const std::string error = doc.open(path);
    const std::string label = shaderLabel(path, shaderDir);
    if (!error.empty()) {
        events.push_back("cannot open " + label + ": " + error);
        return false;
    }
    markers.clear();
    drawnKey.clear();
    lastCursorByte = -1;
    events.push_back("opened " + label + " (" + std::to_string(lineCount(doc.text())) + " lines)");
    return true;
}

bool ShaderEditor::save() {
    const std::string label = shaderLabel(doc.path(), shaderDir);
    const std::string error = doc.save();
    if (!error.empty()) {
        events.push_back("not saved: " + error);
        return false;
    }
    events.push_back("saved " + label + " (" + std::to_string(lineCount(doc.text())) + " lines)");
    return true;
}

DiskEvent ShaderEditor::onDiskChanged() {
    const DiskEvent e = doc.diskChanged();
    const std::string label = shaderLabel(doc.path(), shaderDir);
    const std::string lines = std::to_string(lineCount(doc.text()));
    switch (e) {
        case DiskEvent::Followed:
            events.push_back(label + " changed on disk: buffer follows the disk (" + lines + " lines)");
            break;
        case DiskEvent::KeptBuffer:
            events.push_back(label + " changed on disk with unsaved edits: buffer kept (" + lines +
                             " lines), asking: Reload from disk / Keep mine");
            break;
        case DiskEvent::Unreadable:
            events.push_back(label + " changed on disk but cannot be read: buffer kept");
            break;
        case DiskEvent::None:
        case DiskEvent::SameAsBuffer:
            break;
    }
    return e;
}

void ShaderEditor::setMessages(const std::vector<LogMessage>& messages) {
    markers = markersFor(messages, shaderDir, doc.path());
    const auto firstError =
        std::find_if(markers.begin(), markers.end(), [](const ShaderMarker& m) { return m.error; });
    if (firstError != markers.end()) scrollToLine = firstError->line;
}

std::vector<std::string> ShaderEditor::takeEvents() {
    return std::exchange(events, {});
}

// [SECTION] panel drawing ------------------------------------------------------------------------
namespace {

struct CallbackData {
    ShaderEditor* editor = nullptr;
    int cursorByte = -1;
};

int textCallback(ImGuiInputTextCallbackData* data) {
    auto* cb = static_cast<CallbackData*>(data->UserData);
    ShaderEditor& ed = *cb->editor;
    if (ed.cursorToLine) {
        const std::string_view text(data->Buf, size_t(data->BufTextLen));
        int offset = 0;
        for (int l = 1; l < *ed.cursorToLine; ++l) {
            const size_t nl = text.find('\n', size_t(offset));
            if (nl == std::string_view::npos) break;
            offset = int(nl) + 1;
        }
        data->CursorPos = data->SelectionStart = data->SelectionEnd = offset;
        ed.cursorToLine.reset();
    }
    cb->cursorByte = data->CursorPos;
    return 0;
}

void conflictBar(ShaderEditor& ed) {
    if (!ed.doc.conflict()) return;
    const std::string label = shaderLabel(ed.doc.path(), ed.shaderDir);
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.55f, 0.33f, 0.05f, 1.0f));
    ImGui::BeginChild("changed on disk", ImVec2(0, ImGui::GetFrameHeightWithSpacing() + 8.0f), true);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("changed on disk:");
    ImGui::SameLine();
    if (ImGui::Button("Reload from disk")) {
        ed.doc.reloadFromDisk();
        ed.events.push_back(label + ": reloaded from disk, edits dropped");
    }
    ImGui::SameLine();
    if (ImGui::Button("Keep mine")) {
        ed.doc.keepMine();
        ed.events.push_back(label + ": kept the unsaved edits (save to overwrite the disk)");
    }
    ImGui::EndChild();
    ImGui::PopStyleColor();
}

void markerList(ShaderEditor& ed) {
    if (ed.markers.empty()) return;
    const float rows = float(std::min<size_t>(ed.markers.size(), 4));
    ImGui::BeginChild("messages", ImVec2(0, rows * ImGui::GetTextLineHeightWithSpacing() + 10.0f), true);
    for (size_t i = 0; i < ed.markers.size(); ++i) {
        const ShaderMarker& m = ed.markers[i];
        const ImVec4 colour = m.error ? ImVec4(1.0f, 0.45f, 0.45f, 1.0f) : ImVec4(1.0f, 0.85f, 0.4f, 1.0f);
        ImGui::PushID(int(i));
        ImGui::PushStyleColor(ImGuiCol_Text, colour);
        const std::string text = "line " + std::to_string(m.line) + ": " + m.text;
        if (ImGui::Selectable(text.c_str())) ed.scrollToLine = ed.cursorToLine = m.line;
        ImGui::PopStyleColor();
        ImGui::PopID();
    }
    ImGui::EndChild();
}

// The buffer inside a scrolling child: the gutter (line numbers, markers) drawn beside an
// InputTextMultiline as tall as the text, so both scroll together.
void codeArea(ShaderEditor& ed) {
    const ImGuiStyle& style = ImGui::GetStyle();
    const float lineH = ImGui::GetTextLineHeight();
    const float pad = style.FramePadding.y;  // InputTextMultiline's first line starts this far down
    std::string& text = ed.doc.text();
    const int lines = lineCount(text);
    const float charW = ImGui::CalcTextSize("0").x;
    const int digits = std::max(3, int(std::to_string(lines).size()));
    const float markW = lineH * 0.8f;
    const float gutterW = markW + 4.0f + float(digits) * charW + 8.0f;

    const float childH = ImGui::GetContentRegionAvail().y;
    if (ed.scrollToLine) {
        const float y = pad + float(*ed.scrollToLine - 1) * lineH;
        ImGui::SetNextWindowScroll(ImVec2(-1.0f, std::max(0.0f, y - childH * 0.3f)));
        ed.scrollToLine.reset();
    }
    ImGui::BeginChild("code", ImVec2(0, 0), true, ImGuiWindowFlags_NoMove);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float scrollY = ImGui::GetScrollY();
    const float windowH = ImGui::GetWindowHeight();
    const int first = std::max(1, int((scrollY - pad) / lineH));
    const int last = std::min(lines, first + int(windowH / lineH) + 2);
    const ImU32 numberColour = ImGui::GetColorU32(ImGuiCol_TextDisabled);
    for (int l = first; l <= last; ++l) {
        const std::string number = std::to_string(l);
        const float y = origin.y + pad + float(l - 1) * lineH;
        const float x = origin.x + markW + 4.0f + float(digits - int(number.size())) * charW;
        dl->AddText(ImVec2(x, y), numberColour, number.c_str());
    }
    const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    const ImVec2 clipMin = ImGui::GetWindowPos();
    const ImVec2 clipMax(clipMin.x + ImGui::GetWindowWidth(), clipMin.y + windowH);
    ed.drawnMarkers.clear();
    for (const ShaderMarker& m : ed.markers) {
        if (m.line > lines) continue;
        const ImVec2 a(origin.x, origin.y + pad + float(m.line - 1) * lineH);
        const ImVec2 b(a.x + markW, a.y + lineH);
        if (b.y <= clipMin.y || a.y >= clipMax.y) continue;  // scrolled out of view
        dl->AddRectFilled(a, b, m.error ? IM_COL32(235, 50, 50, 255) : IM_COL32(240, 200, 40, 255), 2.0f);
        if (ImGui::IsMouseHoveringRect(a, b)) ImGui::SetTooltip("%s", m.text.c_str());
        // Visible part, in framebuffer pixels (what a screenshot holds).
        const float y0 = std::max(a.y, clipMin.y), y1 = std::min(b.y, clipMax.y);
        ed.drawnMarkers.push_back(
            {m.line, int(a.x * scale.x), int(y0 * scale.y), int(markW * scale.x), int((y1 - y0) * scale.y)});
    }

    ImGui::SetCursorScreenPos(ImVec2(origin.x + gutterW, origin.y));
    const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 100.0f),
                      float(lines + 1) * lineH + 2.0f * pad);
    CallbackData cb{&ed, -1};
    if (ed.cursorToLine && !ed.doc.text().empty()) ImGui::SetKeyboardFocusHere();
    ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0, 0, 0, 0));
    ImGui::InputTextMultiline("##code", &text, size,
                              ImGuiInputTextFlags_AllowTabInput | ImGuiInputTextFlags_CallbackAlways,
                              textCallback, &cb);
    ImGui::PopStyleColor();
    // Keep the text cursor in view as it moves (the outer child scrolls, not the text box).
    if (cb.cursorByte >= 0 && cb.cursorByte != ed.lastCursorByte) {
        ed.lastCursorByte = cb.cursorByte;
        const float y = pad + float(lineOfOffset(text, size_t(cb.cursorByte)) - 1) * lineH;
        if (y < scrollY)
            ImGui::SetScrollY(y);
        else if (y + lineH + 2.0f * pad > scrollY + windowH)
            ImGui::SetScrollY(y + lineH + 2.0f * pad - windowH);
    }
    ImGui::EndChild();
}

std::string markersKey(const std::vector<ShaderEditor::DrawnMarker>& markers) {
    std::string key;
    for (const auto& m : markers)
        key += std::to_string(m.line) + "@" + std::to_string(m.x) + "," + std::to_string(m.y) + " " +
               std::to_string(m.w) + "x" + std::to_string(m.h) + ";";
    return key;
}

std::string defaultFile(const std::vector<std::string>& files) {
    for (const std::string& f : files)
        if (fs::path(f).extension() == ".frag") return f;
    return files.empty() ? "" : files.front();
}

}  // namespace

void drawShaderEditor(ShaderEditor& ed, bool& open, const Box& pane) {
    ed.focused = false;
    if (!open) {
        ed.drawnMarkers.clear();
        ed.drawnKey.clear();
        return;
    }
    if (!ed.doc.isOpen() && !ed.files.empty()) ed.openFile(defaultFile(ed.files));
    const std::string label = ed.doc.isOpen() ? shaderLabel(ed.doc.path(), ed.shaderDir) : "(no file)";
    if (!beginPaneWindow("Shader editor", &open, pane)) {
        ImGui::End();
        return;
    }
    ed.focused = ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows);
    const ImGuiIO& io = ImGui::GetIO();
    if (ed.focused && io.KeyCtrl && ed.saveKey >= 0 && ImGui::IsKeyPressed(ed.saveKey, false) &&
        ed.doc.isOpen())
        ed.save();

    // Switching files would drop unsaved edits: save or revert first.
    ImGui::BeginDisabled(ed.doc.dirty());
    ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - 220.0f, 120.0f));
    if (ImGui::BeginCombo("##file", label.c_str())) {
        for (const std::string& f : ed.files)
            if (ImGui::Selectable(shaderLabel(f, ed.shaderDir).c_str(), f == ed.doc.path()) &&
                f != ed.doc.path())
                ed.openFile(f);
        ImGui::EndCombo();
    }
    ImGui::EndDisabled();
    if (ed.doc.dirty() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Save or revert before switching files");
    ImGui::SameLine();
    ImGui::BeginDisabled(!ed.doc.dirty());
    if (ImGui::Button("Save (Ctrl+S)")) ed.save();
    ImGui::SameLine();
    if (ImGui::Button("Revert")) {
        ed.openFile(ed.doc.path());
        ed.events.push_back("reverted " + label);
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ed.doc.dirty())
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "modified");
    else
        ImGui::TextDisabled("saved");

    if (ed.doc.isOpen()) {
        conflictBar(ed);
        markerList(ed);
        codeArea(ed);
    }
    ImGui::End();

    const std::string key = markersKey(ed.drawnMarkers);
    if (key != ed.drawnKey) {
        ed.drawnKey = key;
        if (ed.drawnMarkers.empty()) ed.events.push_back("no markers shown");
        for (const auto& m : ed.drawnMarkers)
            ed.events.push_back("marker " + label + ":" + std::to_string(m.line) + " at " +
                                std::to_string(m.x) + "," + std::to_string(m.y) + " " + std::to_string(m.w) +
                                "x" + std::to_string(m.h));
    }
}

}  // namespace plab::ui
