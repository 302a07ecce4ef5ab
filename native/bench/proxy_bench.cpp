// Micro-benchmarks of the watertight proxy (proxy/proxy.h) on a generated 20k-face biped.
// Goal (docs/stages/proxy.md): the proxy path adds <= 0.5 s for a 20k-face input on the 2-core
// machine, i.e. make_proxy plus both label mappings.
//
//   segtransfer_microbench --benchmark_filter=Proxy

#include "fixtures/defects.h"
#include "fixtures/shapes.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/proxy/proxy.h"

#include <benchmark/benchmark.h>

#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace segtransfer {
namespace {

struct Input {
    Mesh mesh;
    std::vector<int> labels;
};

// The biped (`faces` faces) with one defect kind applied (Density and Quads leave it closed;
// see defects.h).
const Input& input(fixtures::DefectKind kind, bool defective, int faces = 20000) {
    static std::map<std::tuple<int, bool, int>, Input> cache;
    auto& slot = cache[{static_cast<int>(kind), defective, faces}];
    if (slot.mesh.triangles.empty()) {
        fixtures::ShapeParams p;
        p.target_faces = faces;
        const fixtures::Shape s = fixtures::make_shape(p);
        Mesh clean = fixtures::to_mesh(s);
        std::vector<int> tri = triangle_labels_from_polygons(clean, s.labels.ids);
        if (!defective) {
            slot = {clean, tri};
        } else {
            const auto d = fixtures::make_defective(clean, tri, kind);
            IntakeOptions o;
            o.allow_non_manifold = true;
            Report r;
            slot.mesh = intake_polygons(d.soup, o, r);
            slot.labels = triangle_labels_from_polygons(slot.mesh, d.labels);
        }
    }
    return slot;
}

// make_proxy + labels to the proxy and back: everything the skeleton method's proxy path adds.
void run(benchmark::State& state, const Input& in, const ProxyOptions& options) {
    for (auto _ : state) {
        Report report;
        const Proxy p = make_proxy(in.mesh, options, Progress(), report);
        const auto on_proxy = proxy_labels_from_input(p, in.mesh, in.labels);
        const auto back = input_labels_from_proxy(p, in.mesh, on_proxy);
        benchmark::DoNotOptimize(back.data());
        state.counters["proxy_triangles"] = p.used ? p.mesh.triangle_count() : 0;
    }
    state.counters["input_triangles"] = in.mesh.triangle_count();
}

void BM_ProxyCleanInput20k(benchmark::State& state) {
    run(state, input(fixtures::DefectKind::All, false), {});
}
void BM_ProxyWeldedSeams20k(benchmark::State& state) {
    run(state, input(fixtures::DefectKind::Seams, true), {});
}
// All defects at once: the repaired path since it exists (the volume before).
void BM_ProxyAllDefects20k(benchmark::State& state) {
    run(state, input(fixtures::DefectKind::All, true), {});
}
void BM_ProxyRepairedHole20k(benchmark::State& state) {
    run(state, input(fixtures::DefectKind::Hole, true), {});
}
void BM_ProxyRepairedFins20k(benchmark::State& state) {
    run(state, input(fixtures::DefectKind::NonManifold, true), {});
}
void BM_ProxyVolumeAllDefects20k(benchmark::State& state) {
    ProxyOptions o;
    o.repair = false;
    run(state, input(fixtures::DefectKind::All, true), o);
}
void BM_ProxyVolumeForced20k(benchmark::State& state) {
    ProxyOptions o;
    o.mode = "volume";
    run(state, input(fixtures::DefectKind::All, false), o);
}

// The voxel of before the triangle aim: voxel_ratio x diagonal (1/200), ~55k proxy triangles.
void BM_ProxyVolumeForcedFine20k(benchmark::State& state) {
    ProxyOptions o;
    o.mode = "volume";
    o.max_triangles = 0;
    run(state, input(fixtures::DefectKind::All, false), o);
}
// A small input gets a small proxy (about min_triangles).
void BM_ProxyVolumeForced3k(benchmark::State& state) {
    ProxyOptions o;
    o.mode = "volume";
    run(state, input(fixtures::DefectKind::All, false, 3000), o);
}

BENCHMARK(BM_ProxyCleanInput20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyWeldedSeams20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyAllDefects20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyRepairedHole20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyRepairedFins20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyVolumeAllDefects20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyVolumeForced20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyVolumeForcedFine20k)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ProxyVolumeForced3k)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace segtransfer
