// Build cost of the structures cone, distance and maxmip read (core/max_pyramid.h, cone_map.h,
// distance_volume.h) on noise maps of 256^2, 512^2, 1024^2 (core/generators.h). Measures only;
// bytes of each structure are reported as the "bytes" counter. Distance volumes are (N/4)^2 x 16.
#include <benchmark/benchmark.h>

#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/generators.h"
#include "core/max_pyramid.h"

namespace {

plab::HeightMap noiseMap(int size) {
    plab::GeneratorSpec g;
    g.name = "noise";
    g.width = size;
    g.height = size;
    return plab::generateHeightMap(g);
}

void BM_MaxPyramid(benchmark::State& state) {
    const plab::HeightMap map = noiseMap(int(state.range(0)));
    size_t bytes = 0;
    for (auto _ : state) {
        const plab::MaxPyramid p(map, plab::Wrap::Repeat);
        bytes = p.bytes();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["bytes"] = double(bytes);
}

void BM_ConeMap(benchmark::State& state) {
    const plab::HeightMap map = noiseMap(int(state.range(0)));
    size_t bytes = 0;
    for (auto _ : state) {
        const plab::MaxPyramid p(map, plab::Wrap::Repeat);  // part of the build
        const plab::ConeMap c(map, plab::Wrap::Repeat, p);
        bytes = c.bytes();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["bytes"] = double(bytes);
}

void BM_DistanceVolume(benchmark::State& state) {
    const int n = int(state.range(0));
    const plab::HeightMap map = noiseMap(n);
    size_t bytes = 0;
    for (auto _ : state) {
        const plab::MaxPyramid p(map, plab::Wrap::Repeat);
        const plab::DistanceVolume v(map, plab::Wrap::Repeat, {n / 4, n / 4, 16}, 0.05f, p);
        bytes = v.bytes();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["bytes"] = double(bytes);
}

BENCHMARK(BM_MaxPyramid)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConeMap)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_DistanceVolume)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
