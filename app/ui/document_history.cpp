// Undo for the whole document (ui/document_history.h).
#include "ui/document_history.h"

#include "io/preset_io.h"
#include "ui/editor_state.h"

namespace plab::ui {

DocumentHistory::Entry DocumentHistory::entryOf(const Preset& doc, std::string what) {
    return {doc, presetToJson(doc, doc.path), std::move(what)};
}

void DocumentHistory::reset(const Preset& doc) {
    mUndo.clear();
    mRedo.clear();
    mCommitted = entryOf(doc);
    mLastSeen = mCommitted.json;
}

void DocumentHistory::push(Entry committed) {
    mUndo.push_back(std::move(committed));
    while (mUndo.size() > mLimit) mUndo.pop_front();
    mRedo.clear();
}

void DocumentHistory::observe(const Preset& doc, bool held) {
    Entry now = entryOf(doc);
    const bool settled = !held && now.json == mLastSeen;
    mLastSeen = now.json;
    if (now.json == mCommitted.json || !settled) return;
    Entry before = std::move(mCommitted);
    mCommitted = std::move(now);
    push(std::move(before));
}

void DocumentHistory::commit(const Preset& doc, std::string what) {
    Entry now = entryOf(doc, std::move(what));
    mLastSeen = now.json;
    if (now.json == mCommitted.json) return;
    Entry before = std::move(mCommitted);
    mCommitted = std::move(now);
    push(std::move(before));
}

bool DocumentHistory::canUndo(const Preset& current) const {
    return !mUndo.empty() || presetToJson(current, current.path) != mCommitted.json;
}

std::string DocumentHistory::undoLabel(const Preset& current) const {
    if (presetToJson(current, current.path) != mCommitted.json || mCommitted.what.empty()) return "edit";
    return mCommitted.what;
}

std::optional<Preset> DocumentHistory::undo(const Preset& current) {
    Entry now = entryOf(current);
    if (now.json != mCommitted.json) {  // a change still pending: back to the committed state
        mRedo.clear();  // that change left whatever could be redone behind
        mRedo.push_back(std::move(now));
        mLastSeen = mCommitted.json;
        return mCommitted.doc;
    }
    if (mUndo.empty()) return std::nullopt;
    mRedo.push_back(std::move(mCommitted));
    mCommitted = std::move(mUndo.back());
    mUndo.pop_back();
    mLastSeen = mCommitted.json;
    return mCommitted.doc;
}

std::optional<Preset> DocumentHistory::redo(const Preset& current) {
    if (mRedo.empty()) return std::nullopt;
    Entry now = entryOf(current);
    if (now.json != mCommitted.json) {  // edited since the undo: that edit is a step, and redo is gone
        observe(current, false);
        mRedo.clear();
        return std::nullopt;
    }
    mUndo.push_back(std::move(mCommitted));
    mCommitted = std::move(mRedo.back());
    mRedo.pop_back();
    mLastSeen = mCommitted.json;
    return mCommitted.doc;
}

Changes changesBetween(const Preset& from, const Preset& to) {
    // Each part compared by its serialised form, the rest of the preset left at its defaults.
    const auto maps = [](const Preset& p) {
        Preset q;
        q.path = p.path;
        q.heightMap = p.heightMap;
        q.albedo = p.albedo;
        q.normalMap = p.normalMap;
        return presetToJson(q, q.path);
    };
    const auto scene = [](const Preset& p) {
        Preset q;
        q.path = p.path;
        q.mesh = p.mesh;
        q.wrap = p.wrap;
        return presetToJson(q, q.path);
    };
    Changes c;
    c.view = true;
    c.maps = maps(from) != maps(to);
    c.scene = scene(from) != scene(to);
    return c;
}

}  // namespace plab::ui
