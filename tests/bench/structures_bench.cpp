// Build cost of the structures cone, distance and maxmip read (core/max_pyramid.h, cone_map.h,
// distance_volume.h) on noise maps of 256^2, 512^2, 1024^2 (core/generators.h). Measures only;
// bytes of each structure are reported as the "bytes" counter. Distance volumes are N^2 x layers
// (second argument: 16 or 32), at s = 0.05 on the map and on bricks with vertical edges.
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
    const int n = int(state.range(0)), layers = int(state.range(1));
    const plab::HeightMap map = noiseMap(n);
    size_t bytes = 0;
    for (auto _ : state) {
        const plab::DistanceVolume v(map, plab::Wrap::Repeat, layers, 0.05f);
        bytes = v.bytes();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["bytes"] = double(bytes);
}

// The cone map at 512^2 (the size of its 2 s budget) for every built-in generator at its defaults,
// and one hemisphere filling the tile (bumps count 1), the slowest relief found: wide cones over
// a long silhouette. Argument: index into plab::generators(), or -1 for the hemisphere.
void BM_ConeMapByGenerator(benchmark::State& state) {
    plab::GeneratorSpec g;
    if (state.range(0) < 0) {
        g.name = "bumps";
        g.params["count"] = 1;
    } else {
        g.name = plab::generators()[size_t(state.range(0))].name;
    }
    g.width = g.height = 512;
    const plab::HeightMap map = plab::generateHeightMap(g);
    for (auto _ : state) {
        const plab::MaxPyramid p(map, plab::Wrap::Repeat);
        const plab::ConeMap c(map, plab::Wrap::Repeat, p);
        benchmark::DoNotOptimize(c.ratios().data());
    }
    state.SetLabel(state.range(0) < 0 ? "bumps count=1" : g.name);
}

void generatorArgs(benchmark::internal::Benchmark* b) {
    for (int i = 0; i < int(plab::generators().size()); ++i) b->Arg(i);
    b->Arg(-1);
}

BENCHMARK(BM_MaxPyramid)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConeMap)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_ConeMapByGenerator)->Apply(generatorArgs)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_DistanceVolume)
    ->ArgsProduct({{256, 512, 1024}, {16, 32}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
