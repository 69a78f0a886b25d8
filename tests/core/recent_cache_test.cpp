// The bounded cache the per-map structures live in (core/recent_cache.h): the most recently used
// entries stay, the least recently used go first, and a value handed out outlives its eviction.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/recent_cache.h"

namespace plab {
namespace {

TEST(RecentCache, KeepsTheMostRecentlyUsedAndBuildsEachKeyOnce) {
    RecentCache<int, std::string> cache(2);
    int builds = 0;
    auto get = [&](int k) {
        return cache.get(k, [&] {
            ++builds;
            return std::make_shared<const std::string>(std::to_string(k));
        });
    };
    const auto a = get(1);
    get(2);
    EXPECT_EQ(*get(1), "1");  // a hit, and 1 is now the most recent
    EXPECT_EQ(builds, 2);
    get(3);  // evicts 2, the least recently used
    EXPECT_EQ(cache.size(), 2u);
    get(1);
    EXPECT_EQ(builds, 3);
    get(2);  // rebuilt: it was evicted
    EXPECT_EQ(builds, 4);
    EXPECT_EQ(cache.size(), 2u);
    EXPECT_EQ(*a, "1");  // a value handed out stays valid whatever the cache drops
}

}  // namespace
}  // namespace plab
