// A long core computation's two hooks for a caller on another thread: a cancel flag it polls
// (between rows, layers or pixels, so it stops within a few milliseconds) and a progress fraction
// it publishes. Both optional: the default control is the blocking command line's. Pure std.
#pragma once

#include <atomic>
#include <stdexcept>

namespace plab {

// Thrown by a computation whose cancel flag was set: nothing it would have returned or cached
// exists (a cancelled structure never enters its cache).
struct WorkCancelled : std::runtime_error {
    WorkCancelled() : std::runtime_error("cancelled") {}
};

struct WorkControl {
    const std::atomic<bool>* cancel = nullptr;  // set by the caller: stop
    std::atomic<float>* progress = nullptr;     // written by the computation, 0..1

    bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
    void throwIfCancelled() const {
        if (cancelled()) throw WorkCancelled();
    }
    void report(double fraction) const {
        if (progress) progress->store(float(fraction), std::memory_order_relaxed);
    }
    // The same cancel flag without the progress (a sub-step whose fraction would mislead).
    WorkControl cancelOnly() const { return {cancel, nullptr}; }
};

}  // namespace plab
