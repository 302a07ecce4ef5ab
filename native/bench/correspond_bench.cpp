// Micro-benchmark of the skeleton correspondence alone (correspond/realizations.h): the eight
// realizations and their consensus for every pair of a benchmark category, the analyses done
// once beforehand; wall time, and CPU time of every thread (the "CPU" column; the realizations run
// in parallel). Goal (issue 11, docs/stages/correspond.md): <= 30 ms a pair on typical
// skeletons. Needs the benchmark unpacked in build/psb; the analyses take a few seconds per
// mesh before the first iteration.
//
//   segtransfer_microbench --benchmark_filter=MatchPsb

#include "segtransfer/correspond/realizations.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/transfer/pipeline.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace segtransfer {
namespace {

struct Analysed {
    Mesh mesh;
    std::vector<SurfaceSkeleton> draws;
};

// The source (the lowest id) and the targets of one category, analysed with the default
// options as `segtransfer match --psb ... --set intake.drop_zero_area=true` does; empty when
// the benchmark is not unpacked.
const std::vector<Analysed>& category_models(const std::string& category, int first_id) {
    static std::map<std::string, std::vector<Analysed>> cache;
    auto it = cache.find(category);
    if (it != cache.end()) return it->second;
    std::vector<Analysed>& models = cache[category];
    const std::string root = std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb/off/";
    TransferOptions o;
    o.intake.drop_zero_area = true;
    for (int id = first_id; id < first_id + 20; ++id) {
        const std::string path = root + std::to_string(id) + ".off";
        if (!std::filesystem::exists(path)) continue;
        Report report;
        Analysed a;
        a.mesh = intake_polygons(read_mesh_file(path), o.intake, report);
        a.draws = analyse_draws(a.mesh, o.analysis, o.skeleton, o.correspond.match_draws, Progress{},
                                report);
        models.push_back(std::move(a));
    }
    if (models.size() < 2) models.clear();
    return models;
}

void match_category(benchmark::State& state, const std::string& category, int first_id) {
    const std::vector<Analysed>& m = category_models(category, first_id);
    if (m.empty()) {
        state.SkipWithError("benchmark data not unpacked in build/psb");
        return;
    }
    const CorrespondOptions options;
    for (auto _ : state)
        for (size_t i = 1; i < m.size(); ++i) {
            Report report;
            benchmark::DoNotOptimize(match_realizations(m[0].mesh, m[0].draws, m[i].mesh,
                                                        m[i].draws, options, Progress{}, report));
        }
    state.counters["pairs"] = static_cast<double>(m.size() - 1);
    state.counters["s_per_pair"] = benchmark::Counter(
        static_cast<double>(m.size() - 1) * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_MatchPsbArmadillo(benchmark::State& state) { match_category(state, "Armadillo", 281); }
void BM_MatchPsbHuman(benchmark::State& state) { match_category(state, "Human", 1); }

#define MATCH_BENCH(fn) \
    BENCHMARK(fn)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true)

MATCH_BENCH(BM_MatchPsbArmadillo);
MATCH_BENCH(BM_MatchPsbHuman);

}  // namespace
}  // namespace segtransfer
