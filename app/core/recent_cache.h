// The in-memory cache of the structures built per height map (max pyramid, cone map, distance
// volume): reopening a preset or switching back to a map reuses them, and only the
// kRecentCacheEntries most recently used of each kind are kept, so an editing session that makes
// many maps does not grow without end (a 10000-edit load test of the editor grew from 300 MB to
// 1 GB resident with unbounded caches). Thread-safe; values are shared, so an evicted structure
// lives on while a caller holds it. Pure core (std only).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace plab {

inline constexpr size_t kRecentCacheEntries = 8;

template <class Key, class Value>
class RecentCache {
public:
    explicit RecentCache(size_t capacity = kRecentCacheEntries) : mCapacity(capacity ? capacity : 1) {}

    // The cached value for `key`, else build() (outside the lock: builds take seconds) and keep it.
    std::shared_ptr<const Value> get(const Key& key, const std::function<std::shared_ptr<const Value>()>& build) {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (auto it = mEntries.find(key); it != mEntries.end()) {
                it->second.lastUse = ++mClock;
                return it->second.value;
            }
        }
        std::shared_ptr<const Value> built = build();
        std::lock_guard<std::mutex> lock(mMutex);
        auto [it, inserted] = mEntries.try_emplace(key, Entry{built, 0});
        it->second.lastUse = ++mClock;  // another thread's build of the same key wins; same value
        while (mEntries.size() > mCapacity) {
            auto oldest = mEntries.begin();
            for (auto e = mEntries.begin(); e != mEntries.end(); ++e)
                if (e->second.lastUse < oldest->second.lastUse) oldest = e;
            mEntries.erase(oldest);
        }
        return it->second.value;
    }

    size_t size() const {
        std::lock_guard<std::mutex> lock(mMutex);
        return mEntries.size();
    }

private:
    struct Entry {
        std::shared_ptr<const Value> value;
        uint64_t lastUse;
    };
    mutable std::mutex mMutex;
    size_t mCapacity;
    uint64_t mClock = 0;
    std::map<Key, Entry> mEntries;
};

}  // namespace plab
