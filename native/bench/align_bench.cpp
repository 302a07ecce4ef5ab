// Micro-benchmarks of the rigid-alignment + nearest-surface-point baseline (align/nearest.h).
// Goal (docs/stages/align.md): a pair of 20k-face meshes in <= 0.2 s on the 2-core machine,
// everything included (preparing the source, aligning, transferring).
//
//   segtransfer_microbench --benchmark_filter=Nearest

#include "segtransfer/align/nearest.h"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace segtransfer {
namespace {

// Icosphere of 20 * 4^level triangles (level 5: 20480), deformed by a smooth asymmetric bump
// field so the PCA axes are distinct and the surface is not a sphere.
Mesh bumpy_blob(int level, double phase, const Eigen::Matrix3d& rotation, double scale) {
    Mesh m;
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    m.positions = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                   {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                   {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
            return mid[key] = m.vertex_count() - 1;
        };
        std::vector<std::array<int, 3>> next;
        for (const auto& f : m.triangles) {
            const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
            next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
        }
        m.triangles = std::move(next);
    }
    for (Vec3& p : m.positions) {
        p.normalize();
        const double r = 1.0 + 0.25 * std::sin(3.0 * p.x() + phase) * std::cos(2.0 * p.y()) +
                         0.15 * p.z() * p.z() * p.z();
        p = scale * rotation * Vec3(1.8 * r * p.x(), r * p.y(), 0.6 * r * p.z());
    }
    m.triangle_polygon.resize(m.triangles.size());
    for (int t = 0; t < m.triangle_count(); ++t) m.triangle_polygon[t] = t;
    m.polygon_count = m.triangle_count();
    return m;
}

struct Pair {
    Mesh source, target;
    std::vector<int> labels;
};

const Pair& generated_pair() {
    static const Pair pair = [] {
        Pair p;
        p.source = bumpy_blob(5, 0.0, Eigen::Matrix3d::Identity(), 1.0);
        p.target = bumpy_blob(5, 0.3,
                              Eigen::AngleAxisd(1.0, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
                              2.5);
        p.labels.resize(p.source.triangles.size());
        for (int t = 0; t < p.source.triangle_count(); ++t) {
            const Vec3 c = triangle_centroid(p.source, t);
            p.labels[t] = (c.x() > 0) + 2 * (c.y() > 0);
        }
        return p;
    }();
    return pair;
}

Mesh read_off(const std::string& path) {
    std::ifstream in(path);
    std::string magic;
    int nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    Mesh m;
    m.positions.resize(nv);
    for (auto& p : m.positions) in >> p.x() >> p.y() >> p.z();
    m.triangles.resize(nf);
    for (auto& f : m.triangles) {
        int k = 0;
        in >> k >> f[0] >> f[1] >> f[2];
    }
    m.triangle_polygon.resize(nf);
    for (int t = 0; t < nf; ++t) m.triangle_polygon[t] = t;
    m.polygon_count = nf;
    return m;
}

std::vector<int> read_labels(const std::string& path, int faces) {
    std::ifstream in(path);
    std::vector<int> labels(faces, -1);
    std::map<std::string, int> ids;
    std::string name, line;
    while (std::getline(in, name) && std::getline(in, line)) {
        const int id = ids.emplace(name, static_cast<int>(ids.size())).first->second;
        std::istringstream faces_in(line);
        for (int f; faces_in >> f;)
            if (f >= 1 && f <= faces) labels[f - 1] = id;
    }
    return labels;
}

// Human 2 (20096 faces) -> Human 6 (20192 faces) of the benchmark, when it is unpacked.
const Pair* psb_pair() {
    static const std::unique_ptr<Pair> pair = []() -> std::unique_ptr<Pair> {
        const std::string root = std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb";
        if (!std::filesystem::exists(root + "/off/2.off") ||
            !std::filesystem::exists(root + "/off/6.off"))
            return nullptr;
        auto p = std::make_unique<Pair>();
        p->source = read_off(root + "/off/2.off");
        p->target = read_off(root + "/off/6.off");
        p->labels = read_labels(root + "/labels/Human/2_labels.txt", p->source.triangle_count());
        return p;
    }();
    return pair.get();
}

void run_pair(benchmark::State& state, const Pair& pair) {
    double align = 0.0, nearest = 0.0;
    for (auto _ : state) {
        NearestSource source(pair.source, pair.labels, AlignOptions{});
        Report report;
        const RigidAlignment a = source.align(pair.target, Progress{}, report);
        benchmark::DoNotOptimize(source.transfer(pair.target, a, Progress{}, report));
        align += report.seconds("align");
        nearest += report.seconds("nearest");
    }
    state.counters["align_s"] = benchmark::Counter(align / state.iterations());
    state.counters["nearest_s"] = benchmark::Counter(nearest / state.iterations());
    state.counters["faces"] = pair.source.triangle_count() + pair.target.triangle_count();
}

void BM_NearestPairGenerated20k(benchmark::State& state) { run_pair(state, generated_pair()); }

void BM_NearestPairPsbHuman(benchmark::State& state) {
    const Pair* pair = psb_pair();
    if (!pair) {
        state.SkipWithError("benchmark data not unpacked in build/psb");
        return;
    }
    run_pair(state, *pair);
}

void BM_NearestPrepareSource20k(benchmark::State& state) {
    const Pair& pair = generated_pair();
    for (auto _ : state) {
        NearestSource source(pair.source, pair.labels, AlignOptions{});
        benchmark::ClobberMemory();
    }
}

void BM_NearestAlign20k(benchmark::State& state) {
    const Pair& pair = generated_pair();
    const NearestSource source(pair.source, pair.labels, AlignOptions{});
    for (auto _ : state) {
        Report report;
        benchmark::DoNotOptimize(source.align(pair.target, Progress{}, report));
    }
}

void BM_NearestTransfer20k(benchmark::State& state) {
    const Pair& pair = generated_pair();
    const NearestSource source(pair.source, pair.labels, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(pair.target, Progress{}, report);
    for (auto _ : state) benchmark::DoNotOptimize(source.transfer(pair.target, a, Progress{}, report));
}

#define NEAREST_BENCH(fn) \
    BENCHMARK(fn)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true)

NEAREST_BENCH(BM_NearestPairGenerated20k);
NEAREST_BENCH(BM_NearestPairPsbHuman);
NEAREST_BENCH(BM_NearestPrepareSource20k);
NEAREST_BENCH(BM_NearestAlign20k);
NEAREST_BENCH(BM_NearestTransfer20k);

}  // namespace
}  // namespace segtransfer
