// splitmix64: uniform doubles in [0, 1) from an integer hash, the same on every standard library
// (std:: distributions are not). Shared by the tests that draw random rays.
#pragma once

#include <cstdint>

namespace plab::test {

struct HashRng {
    uint64_t state;
    double next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
};

}  // namespace plab::test
