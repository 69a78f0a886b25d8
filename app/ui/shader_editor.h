// In-app shader editing: a text buffer over one of the current variant's shader files, saved
// atomically (temporary file in the same directory, then rename) so the host's file watcher and
// hot reload see it like any editor's save; markers on the lines the last build named. Unsaved
// edits are never replaced by a change on disk: the panel keeps the buffer and asks. No GL here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ui/editor_state.h"
#include "ui/layout.h"

namespace plab::ui {

// Writes `text` to `path` through a temporary file in the same directory and a rename, so a
// reader (or a watcher) never sees a half-written file and a failure leaves the old one intact.
// Returns "" on success, else what went wrong.
std::string writeFileAtomic(const std::string& path, const std::string& text);

// What a disk check did with the buffer (the host logs it).
enum class DiskEvent {
    None,          // the file is what the buffer was based on (e.g. a touch)
    SameAsBuffer,  // the disk now holds exactly the buffer (our own save, or the same edit)
    Followed,      // no unsaved edits: the buffer now holds the disk's text
    KeptBuffer,    // unsaved edits: the buffer is kept, the disk's text waits in conflict()
    Unreadable,    // the file could not be read (deleted, permissions): the buffer is kept
};
const char* diskEventName(DiskEvent e);

// The document: a file's text, the disk text it is based on, and a pending conflict.
class ShaderDocument {
public:
    // Reads `path`; returns "" or the error (the document is left unchanged on error).
    std::string open(const std::string& path);
    bool isOpen() const { return !mPath.empty(); }
    const std::string& path() const { return mPath; }
    std::string& text() { return mText; }
    const std::string& text() const { return mText; }
    bool dirty() const { return mText != mBase; }

    // Saves the buffer atomically; on success it becomes the base and any conflict is resolved
    // in its favour. Returns "" or the error.
    std::string save();
    // Re-reads the file after the watcher reported it.
    DiskEvent diskChanged();
    const std::optional<std::string>& conflict() const { return mConflict; }  // the disk's text
    void reloadFromDisk();  // conflict: take the disk's text, drop the edits
    void keepMine();        // conflict: keep the edits; the disk's text becomes the base (still dirty)
    // Appends one line (a newline is added before it when the text does not end with one).
    // Returns the new line's number (1-based).
    int appendLine(const std::string& line);

private:
    std::string mPath;
    std::string mText;  // the buffer
    std::string mBase;  // the disk text the buffer was opened, saved or resolved from
    std::optional<std::string> mConflict;
};

int lineCount(const std::string& text);  // lines as an editor numbers them ("" = 1, "a\n" = 2)
// Byte offset of the start of 1-based `line` (clamped to the text).
size_t lineStartOffset(const std::string& text, int line);
// 1-based line of byte `offset`.
int lineOfOffset(const std::string& text, size_t offset);

// A build message on a line of the open file.
struct ShaderMarker {
    int line = 0;
    bool error = true;  // else a warning
    std::string text;
};
// The messages that name `path`: their `file` is relative to `shaderDir` (or absolute). Sorted by
// line; messages with no line are left out.
std::vector<ShaderMarker> markersFor(const std::vector<LogMessage>& messages, const std::string& shaderDir,
                                     const std::string& path);
// `path` relative to `shaderDir` when inside it, else unchanged (for labels and logs).
std::string shaderLabel(const std::string& path, const std::string& shaderDir);
// The entry of `files` that names the same file as `name` (absolute, or relative to `shaderDir`),
// or "" when none does.
std::string matchShaderFile(const std::string& name, const std::vector<std::string>& files,
                            const std::string& shaderDir);

// The panel: a file combo over the variant's shader files, the buffer with a line gutter and
// markers, save / revert, the "changed on disk" bar and the clickable message list.
struct ShaderEditor {
    ShaderDocument doc;
    std::vector<std::string> files;     // choices (Renderer::shaderFiles), set by the host
    std::string shaderDir;              // set by the host
    std::vector<ShaderMarker> markers;  // for doc.path(), from the last build
    std::optional<int> scrollToLine;    // 1-based, consumed by the next draw
    std::optional<int> cursorToLine;    // 1-based, moves the text cursor there (a click in the list)
    std::vector<std::string> events;    // what the panel did, for the host's log (takeEvents)
    int saveKey = -1;                   // native key code of S (Ctrl+S saves while the panel has focus)
    // Where the last draw put each visible marker: line and rectangle in framebuffer pixels.
    struct DrawnMarker {
        int line = 0;
        int x = 0, y = 0, w = 0, h = 0;
    };
    std::vector<DrawnMarker> drawnMarkers;
    std::string drawnKey;     // drawnMarkers as text, to log only when they change
    int lastCursorByte = -1;  // the text cursor last frame (the view follows it when it moves)
    bool focused = false;     // the panel had the keyboard focus in the last draw

    // Opens `path` (one of `files`); logs and returns false on failure.
    bool openFile(const std::string& path);
    bool save();  // logs the outcome
    // The host calls this when the watcher reports doc.path(); logs what it did.
    DiskEvent onDiskChanged();
    // Takes the last build's messages (call when a build result arrives). Scrolls to the first
    // error in this file when there is one.
    void setMessages(const std::vector<LogMessage>& messages);
    std::vector<std::string> takeEvents();
};

// Draws the panel (between NewFrame and Render) while `open`, in its pane (ui/layout.h).
void drawShaderEditor(ShaderEditor& editor, bool& open, const Box& pane);

}  // namespace plab::ui
