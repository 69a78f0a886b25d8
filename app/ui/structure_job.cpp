// StructureJob (ui/structure_job.h): one worker thread per requested structure set.
#include "ui/structure_job.h"

#include <exception>
#include <utility>

#include "core/technique_table.h"
#include "ui/worker.h"

namespace plab::ui {

namespace {
unsigned neededStructures(const TechniqueSettings& s) {
    const TechniqueInfo* info = findTechnique(s.kind);
    unsigned needs = info ? info->structures : kNoStructure;
    if (!(s.heightScale > 0.0f)) needs &= ~unsigned(kNeedsDistanceVolume);  // nothing to build at s = 0
    return needs;
}
}  // namespace

StructureKey structureKey(const TechniqueSettings& settings, const HeightMap& map, uint64_t mapHash, Wrap wrap,
                          bool exactScale) {
    const TechniqueSettings s = settings.sanitized();
    StructureKey k;
    k.needs = int(neededStructures(s));
    if (k.needs == 0 || map.empty()) return StructureKey{};
    k.mapHash = mapHash;
    k.width = map.width();
    k.height = map.height();
    k.wrap = int(wrap);
    if (k.needs & kNeedsDistanceVolume) {
        k.layers = s.distanceLayers;
        if (exactScale) k.heightScale = s.heightScale;
    }
    return k;
}

std::string structureName(const TechniqueSettings& settings) {
    const unsigned needs = neededStructures(settings.sanitized());
    if (needs & kNeedsConeMap) return "cone map";
    if (needs & kNeedsDistanceVolume) return "distance volume";
    if (needs & kNeedsMaxPyramid) return "max pyramid";
    return "";
}

StructureJob::StructureJob(std::function<void()> onDone, Work work) : mOnDone(std::move(onDone)), mWork(std::move(work)) {
    if (!mWork)
        mWork = [](const TechniqueSettings& s, const HeightMap& map, Wrap wrap, const WorkControl& control) {
            techniqueResources(s, map, wrap, control);
        };
}

StructureJob::~StructureJob() {
    cancel();
    for (auto& w : mDropped)
        if (w->thread.joinable()) w->thread.join();
}

bool StructureJob::ready(const StructureKey& key, const TechniqueSettings& settings, const HeightMap& map, Wrap wrap) {
    if (key.needs == 0 || mBuilt.count(key)) return true;
    if (mCurrent && mCurrent->key == key) return false;  // on its way
    if (mFailed.count(key)) return false;
    cancel();
    auto w = std::make_unique<Worker>();
    w->key = key;
    w->name = structureName(settings);
    w->start = std::chrono::steady_clock::now();
    Worker* raw = w.get();
    // The worker owns copies: the document's map may change (or go) while it runs.
    w->thread = std::thread([raw, work = mWork, onDone = mOnDone, s = settings, m = map, wrap] {
        ui::Worker::runThreadStart();  // the ui layer's worker class, not this file's struct
        try {
            work(s, m, wrap, WorkControl{&raw->cancel, &raw->progress});
        } catch (const WorkCancelled&) {
            raw->cancelled = true;
        } catch (const std::exception& e) {
            raw->error = e.what();
        } catch (...) {
            raw->error = "unknown error";
        }
        raw->done.store(true, std::memory_order_release);
        if (onDone) onDone();
    });
    mCurrent = std::move(w);
    return false;
}

void StructureJob::cancel() {
    if (!mCurrent) return;
    mCurrent->cancel.store(true, std::memory_order_relaxed);
    mDropped.push_back(std::move(mCurrent));
}

StructureJob::Poll StructureJob::poll() {
    for (auto it = mDropped.begin(); it != mDropped.end();) {
        if ((*it)->done.load(std::memory_order_acquire)) {
            (*it)->thread.join();
            mCancelledCount += (*it)->cancelled ? 1 : 0;
            it = mDropped.erase(it);
        } else {
            ++it;
        }
    }
    if (!mCurrent) return Poll::Idle;
    if (!mCurrent->done.load(std::memory_order_acquire)) return Poll::Running;
    mCurrent->thread.join();
    const bool ok = mCurrent->error.empty();
    mError = ok ? std::string() : mCurrent->name + ": " + mCurrent->error;
    (ok ? mBuilt : mFailed).insert(mCurrent->key);
    if (ok && mCurrent->key.heightScale != 0.0f) {  // the renderer keeps that volume across scale changes
        StructureKey anyScale = mCurrent->key;
        anyScale.heightScale = 0.0f;
        mBuilt.insert(anyScale);
    }
    mCurrent.reset();
    return ok ? Poll::Finished : Poll::Failed;
}

std::optional<StructureKey> StructureJob::building() const {
    if (!mCurrent) return std::nullopt;
    return mCurrent->key;
}

float StructureJob::progress() const {
    return mCurrent ? mCurrent->progress.load(std::memory_order_relaxed) : 0.0f;
}

double StructureJob::elapsedSeconds() const {
    if (!mCurrent) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - mCurrent->start).count();
}

}  // namespace plab::ui
