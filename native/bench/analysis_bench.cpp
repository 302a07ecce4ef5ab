// Micro-benchmarks of the per-vertex analysis (analysis/msp.h, analysis/agd.h) on a generated
// 20k-face biped, on one thread so that the figures do not depend on the machine's load.
// Goal (issue 10, docs/stages/skeleton.md): MSP + gradient + AGD + skeleton for a 20k-face mesh
// in <= 0.3 s on the 2-core machine; these are the two largest parts of it.
//
//   segtransfer_microbench --benchmark_filter=Analysis
//
// The defaults of AnalysisOptions: 16 slice directions, 48 AGD sources; MSP on every vertex (0)
// and on vertices more than one edge apart (1, the default from 8k vertices).
//
// Each benchmark also reports a checksum of its output (counter `checksum`), so that a change
// meant to be faster only can be checked to give bit-identical values.

#include "fixtures/shapes.h"

#include "segtransfer/analysis/agd.h"
#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/analysis/msp.h"
#include "segtransfer/analysis/msp_gradient.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace segtransfer {
namespace {
// (own names: the benchmarks may be compiled as one unit)
namespace analysis_bench {

struct Input {
    Mesh mesh;
    MeshTopology topo;
};

const Input& biped20k() {
    static const Input in = [] {
        fixtures::ShapeParams p;
        p.target_faces = 20000;
        Input out;
        out.mesh = fixtures::to_mesh(fixtures::make_shape(p));
        out.topo = build_topology(out.mesh);
        return out;
    }();
    return in;
}

// The least of the repetitions: on a shared machine the load only ever adds time.
double least(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// The bits of the values, folded (FNV-1a), shown as a double counter (low 48 bits).
double checksum(const std::vector<double>& values) {
    std::uint64_t h = 1469598103934665603ull;
    for (double x : values) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
    }
    return static_cast<double>(h & ((1ull << 48) - 1));
}

void BM_AnalysisMsp20k(benchmark::State& state) {
    const Input& in = biped20k();
    const int skip_hops = static_cast<int>(state.range(0));
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    MspValues values;
    for (auto _ : state) {
        Report report;
        values = compute_msp(in.mesh, in.topo, 16, Progress(), report, skip_hops);
        benchmark::DoNotOptimize(values.perimeter.data());
    }
    std::vector<double> all = values.perimeter;
    all.insert(all.end(), values.depth.begin(), values.depth.end());
    all.insert(all.end(), values.inscribed.begin(), values.inscribed.end());
    for (const Vec3& n : values.plane_normal) all.insert(all.end(), {n.x(), n.y(), n.z()});
    state.counters["checksum"] = checksum(all);
    state.counters["steps"] = static_cast<double>(values.steps);
}
BENCHMARK(BM_AnalysisMsp20k)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ComputeStatistics("min", least)->ReportAggregatesOnly(true);

void BM_AnalysisMspGradient20k(benchmark::State& state) {
    const Input& in = biped20k();
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    static const std::vector<double> msp = [&] {
        Report report;
        return compute_msp(in.mesh, in.topo, 16, Progress(), report, 1).perimeter;
    }();
    const double radius = 0.02 * in.topo.bbox_diagonal;  // analysis.gradient_radius's default
    std::vector<double> gradient;
    for (auto _ : state) {
        gradient = compute_msp_gradient(in.mesh, in.topo, msp, radius, Progress(),
                                        static_cast<int>(state.range(0)));
        benchmark::DoNotOptimize(gradient.data());
    }
    state.counters["checksum"] = checksum(gradient);
}
BENCHMARK(BM_AnalysisMspGradient20k)->Arg(0)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ComputeStatistics("min", least)->ReportAggregatesOnly(true);

void BM_AnalysisAgd20k(benchmark::State& state) {
    const Input& in = biped20k();
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    std::vector<double> agd;
    for (auto _ : state) {
        agd = compute_agd(in.mesh, in.topo, static_cast<int>(state.range(0)), Progress());
        benchmark::DoNotOptimize(agd.data());
    }
    state.counters["checksum"] = checksum(agd);
}
BENCHMARK(BM_AnalysisAgd20k)->Arg(48)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ComputeStatistics("min", least)->ReportAggregatesOnly(true);

}  // namespace analysis_bench
}  // namespace
}  // namespace segtransfer
