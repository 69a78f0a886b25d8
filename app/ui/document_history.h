// Undo and redo for the whole document (the preset being edited): every change a control makes,
// the technique, maps, mesh, light, camera, effects, is one step; a slider drag, a text edit or an
// orbit or pan in the viewport is one step however many frames it lasts (it is committed when
// nothing is held any more and the document has stopped changing); the history is bounded. GL-free:
// the host calls observe() once a frame and applies what undo()/redo() return.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>

#include "core/preset.h"

namespace plab::ui {

inline constexpr size_t kUndoSteps = 100;

class DocumentHistory {
public:
    explicit DocumentHistory(size_t limit = kUndoSteps) : mLimit(limit == 0 ? 1 : limit) {}

    // A new document (opened, or the editor started): no history; `doc` is the committed state.
    void reset(const Preset& doc);
    // Once a frame, after the controls ran. `held`: a control is active or a viewport drag is on.
    // A document that differs from the committed state becomes a step once nothing is held and it
    // is the same as at the last call (it stopped changing): the committed state goes onto the undo
    // history (the oldest dropped past the limit), the redo history is cleared.
    void observe(const Preset& doc, bool held);
    // A change made in one go by the host (the accuracy panel's "cheapest" button): what was
    // pending is committed first, then `doc` is committed as a step named `what`.
    void commit(const Preset& doc, std::string what);
    // The document to show instead of `current`, or nullopt when there is nothing to undo / redo.
    // A change not yet committed (a drag still held) is undone as a step of its own.
    std::optional<Preset> undo(const Preset& current);
    std::optional<Preset> redo(const Preset& current);

    bool canUndo(const Preset& current) const;
    bool canRedo() const { return !mRedo.empty(); }
    // The name of the step undo() would undo: the host's `what`, or "edit".
    std::string undoLabel(const Preset& current) const;
    size_t undoSteps() const { return mUndo.size(); }
    size_t redoSteps() const { return mRedo.size(); }

private:
    struct Entry {
        Preset doc;
        std::string json;  // its serialised form, what "the same document" means
        std::string what;  // the step that left this state
    };
    static Entry entryOf(const Preset& doc, std::string what = "");
    void push(Entry committed);

    std::deque<Entry> mUndo, mRedo;  // oldest first
    Entry mCommitted;
    std::string mLastSeen;  // the document's JSON at the last observe()
    size_t mLimit;
};

// What the renderer must redo to show `to` after `from`: maps (height map, albedo, normal map),
// scene (mesh, wrap) or view (everything else).
struct Changes;
Changes changesBetween(const Preset& from, const Preset& to);

}  // namespace plab::ui
