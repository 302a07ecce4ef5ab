// Micro-benchmarks of one large polygon's triangulation (mesh/triangulate.h): a non-convex star
// (half its corners reflex) and a convex circle of N corners. Ear clipping tests an ear only
// against the reflex corners in the grid cells its triangle covers, so both grow about linearly
// in N (docs/reliability.md, "Found and fixed"; it was quadratic: 20,000 star corners 1.3 s).
//
//   segtransfer_microbench --benchmark_filter=Triangulate

#include "fixtures/broken_meshes.h"

#include "segtransfer/mesh/triangulate.h"

#include <benchmark/benchmark.h>

#include <array>
#include <vector>

namespace segtransfer {
namespace {

void run(benchmark::State& state, const PolygonSoup& soup) {
    const int n = soup.sizes[0];
    std::vector<std::array<int, 3>> out;
    for (auto _ : state) {
        out.clear();
        benchmark::DoNotOptimize(triangulate_polygon(soup.positions, soup.indices.data(), n, out));
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_TriangulateStar(benchmark::State& state) {
    run(state, fixtures::nonconvex_ngon(static_cast<int>(state.range(0))));
}

void BM_TriangulateCircle(benchmark::State& state) {
    run(state, fixtures::circle_polygon(static_cast<int>(state.range(0))));
}

BENCHMARK(BM_TriangulateStar)->RangeMultiplier(10)->Range(200, 200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TriangulateCircle)->RangeMultiplier(10)->Range(200, 200000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace segtransfer
