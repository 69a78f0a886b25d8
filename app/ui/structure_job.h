// The structures a technique reads (max pyramid, cone map, distance volume: core/technique.h's
// techniqueResources, which fills the core's in-memory caches) built on a worker thread, so the
// editor's UI thread never waits for one: it asks whether a technique's structures are ready,
// draws a fallback meanwhile, and uploads (GL, on the UI thread) once the worker is done. A new
// request cancels the old one: its cancel flag is set, which the core builders poll between rows
// or layers (core/work_control.h), so a dropped worker ends within one of them, caches nothing,
// and is joined once it has. Progress is the builder's fraction done. Pure std + core; GL-free.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "core/heightmap.h"
#include "core/technique.h"
#include "core/work_control.h"

namespace plab::ui {

// What a technique's structures depend on: the map's content, wrap, and for `distance` its layers and
// (when `exactScale`) its height scale; kind 0 = none needed.
struct StructureKey {
    uint64_t mapHash = 0;
    int width = 0, height = 0;
    int wrap = 0;
    int needs = 0;  // the technique table's structure bits
    int layers = 0;
    float heightScale = 0.0f;
    auto tie() const { return std::tie(mapHash, width, height, wrap, needs, layers, heightScale); }
    bool operator<(const StructureKey& o) const { return tie() < o.tie(); }
    bool operator==(const StructureKey& o) const { return tie() == o.tie(); }
};
// `mapHash` is the caller's HeightMap::contentHash() (hashing a 2048^2 map each frame costs ms).
// Without `exactScale` the distance volume's height scale is left out of the key: the renderer keeps
// an uploaded volume across view changes and rescales it (gl/renderer.h setView).
StructureKey structureKey(const TechniqueSettings& settings, const HeightMap& map, uint64_t mapHash, Wrap wrap,
                          bool exactScale);
// "cone map", "distance volume", "max pyramid" (the largest one the technique needs), "" for none.
std::string structureName(const TechniqueSettings& settings);

class StructureJob {
public:
    // `work` builds the structures (default: techniqueResources), polling the control's cancel flag
    // and reporting its progress; `onDone` runs on the worker when it ends (the editor wakes its
    // event loop). Both may be empty. A work that throws WorkCancelled was cancelled, not failed.
    using Work = std::function<void(const TechniqueSettings&, const HeightMap&, Wrap, const WorkControl&)>;
    explicit StructureJob(std::function<void()> onDone = {}, Work work = {});
    ~StructureJob();  // cancels and joins every worker
    StructureJob(const StructureJob&) = delete;
    StructureJob& operator=(const StructureJob&) = delete;

    // Whether `settings`' structures for `key` are built (by a worker of this job, or need none).
    // When not, and no worker is building that key, one starts (dropping the current one's result);
    // a key whose build failed is not retried.
    bool ready(const StructureKey& key, const TechniqueSettings& settings, const HeightMap& map, Wrap wrap);

    enum class Poll { Idle, Running, Finished, Failed };
    // Once a frame: Finished (once) when the current worker has just ended with its structures
    // built (a distance key with its height scale also marks the key without it built); Failed (once) when it threw (error()). Joins the dropped workers that have ended.
    Poll poll();
    bool running() const { return bool(mCurrent); }
    bool built(const StructureKey& key) const { return key.needs == 0 || mBuilt.count(key) > 0; }
    std::optional<StructureKey> building() const;
    std::string buildingName() const { return mCurrent ? mCurrent->name : std::string(); }
    double elapsedSeconds() const;  // of the current worker
    float progress() const;         // of the current worker: its builder's fraction done, 0..1
    const std::string& error() const { return mError; }
    size_t droppedWorkers() const { return mDropped.size(); }  // still finishing
    size_t cancelledWorkers() const { return mCancelledCount; }  // dropped ones that ended early, so far
    // Drops the current worker: its cancel flag is set and it ends early in the background.
    void cancel();

private:
    struct Worker {
        StructureKey key;
        std::string name;
        std::chrono::steady_clock::time_point start;
        std::atomic<bool> cancel{false};
        std::atomic<float> progress{0.0f};
        std::atomic<bool> done{false};
        bool cancelled = false;  // ended by WorkCancelled; written by the worker before `done`
        std::string error;       // likewise
        std::thread thread;
    };
    std::function<void()> mOnDone;
    Work mWork;
    std::unique_ptr<Worker> mCurrent;
    std::vector<std::unique_ptr<Worker>> mDropped;
    std::set<StructureKey> mBuilt;
    std::set<StructureKey> mFailed;  // not retried: ready() stays false, error() says why
    std::string mError;
    size_t mCancelledCount = 0;
};

}  // namespace plab::ui
