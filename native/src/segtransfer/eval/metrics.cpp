// Chen et al. 2009 partition metrics and label accuracy. Conventions follow the benchmark's
// segEval (EvaluationMethods.h) except where docs/stages/eval.md says otherwise.

#include "segtransfer/eval/metrics.h"

#include "segtransfer/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace segtransfer {

namespace detail {
// Defined in segments.cpp: CD from cut flags and Dijkstra distances already computed.
double cut_discrepancy_from(const std::vector<char>& cut_a, const std::vector<double>& dist_to_a,
                            const std::vector<char>& cut_b, const std::vector<double>& dist_to_b,
                            double radius);
}  // namespace detail

namespace {

// One side of a comparison: connected segments, their count and area, the cut vertices and the
// distance of every vertex from the cuts.
struct Side {
    std::vector<int> segment;
    int count = 0;
    std::vector<double> area;
    std::vector<int> faces;
    std::vector<char> cut;
    std::vector<double> dist;
};

Side make_side(const Mesh& mesh, const MeshEdges& edges, const std::vector<double>& tri_area,
               const std::vector<int>& labels) {
    Side s;
    s.segment = connected_segments(mesh, edges, labels);
    s.count = s.segment.empty() ? 0 : *std::max_element(s.segment.begin(), s.segment.end()) + 1;
    s.area.assign(s.count, 0.0);
    s.faces.assign(s.count, 0);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        s.area[s.segment[t]] += tri_area[t];
        ++s.faces[s.segment[t]];
    }
    s.cut = cut_vertices(mesh, edges, s.segment);
    s.dist = edge_distances_from(mesh, edges, s.cut);
    return s;
}

double pairs(double n) { return n * (n - 1) / 2; }

// Everything but CD from the sparse contingency table of candidate (a) and truth (b) segments.
PartitionMetrics compare_sides(const Side& a, const Side& b, const std::vector<double>& tri_area) {
    const int nt = static_cast<int>(tri_area.size());
    // Cells of the contingency table that some triangle falls into, by sorting the cell keys.
    std::vector<std::pair<std::int64_t, int>> keyed(nt);
    for (int t = 0; t < nt; ++t)
        keyed[t] = {static_cast<std::int64_t>(a.segment[t]) * b.count + b.segment[t], t};
    std::sort(keyed.begin(), keyed.end());
    std::vector<int> cell_a, cell_b, cell_faces;
    std::vector<double> cell_area;
    for (int k = 0; k < nt; ++k) {
        if (k == 0 || keyed[k].first != keyed[k - 1].first) {
            cell_a.push_back(static_cast<int>(keyed[k].first / b.count));
            cell_b.push_back(static_cast<int>(keyed[k].first % b.count));
            cell_faces.push_back(0);
            cell_area.push_back(0.0);
        }
        ++cell_faces.back();
        cell_area.back() += tri_area[keyed[k].second];
    }
    const size_t cells = cell_a.size();
    double total_area = 0;
    for (double x : a.area) total_area += x;

    PartitionMetrics m;  // m.cd is filled by the caller, which knows the mesh radius

    // Hamming distance (Huang and Dom 1995), area based: Rm = missing rate = truth area not in
    // the best-overlapping candidate segment of each truth segment; Rf the other way round.
    std::vector<double> best_for_a(a.count, 0.0), best_for_b(b.count, 0.0);
    for (size_t c = 0; c < cells; ++c) {
        best_for_a[cell_a[c]] = std::max(best_for_a[cell_a[c]], cell_area[c]);
        best_for_b[cell_b[c]] = std::max(best_for_b[cell_b[c]], cell_area[c]);
    }
    double matched_b = 0, matched_a = 0;
    for (double x : best_for_b) matched_b += x;
    for (double x : best_for_a) matched_a += x;
    m.rm = total_area > 0 ? (total_area - matched_b) / total_area : 0.0;
    m.rf = total_area > 0 ? (total_area - matched_a) / total_area : 0.0;
    m.hd = (m.rm + m.rf) / 2;

    // Rand index over triangle pairs (counts, not areas), from the contingency table:
    // 1 - RI = (sum C(n_i,2) + sum C(m_j,2) - 2 sum C(n_ij,2)) / C(N,2).
    if (nt > 1) {
        double s = 0;
        for (int n : a.faces) s += pairs(n);
        for (int n : b.faces) s += pairs(n);
        for (int n : cell_faces) s -= 2 * pairs(n);
        m.ri = s / pairs(nt);
    }

    // Consistency errors (Martin et al. 2001) as segEval's GCEa/LCEa: the refinement error of a
    // triangle is 1 - area(A_i & B_j) / area(A_i), summed with weight 1 per triangle.
    if (a.count > 1 && b.count > 1) {
        double sum_ab = 0, sum_ba = 0, sum_min = 0;
        for (size_t c = 0; c < cells; ++c) {
            const double e_ab = 1 - cell_area[c] / a.area[cell_a[c]];
            const double e_ba = 1 - cell_area[c] / b.area[cell_b[c]];
            sum_ab += cell_faces[c] * e_ab;
            sum_ba += cell_faces[c] * e_ba;
            sum_min += cell_faces[c] * std::min(e_ab, e_ba);
        }
        m.gce = std::min(sum_ab, sum_ba) / nt;
        m.lce = sum_min / nt;
    }
    return m;
}

void check_triangle_labels(const Mesh& mesh, const std::vector<int>& labels, const char* what) {
    if (static_cast<int>(labels.size()) != mesh.triangle_count())
        throw InputError(std::string(what) + " has " + std::to_string(labels.size()) +
                         " labels but the mesh has " + std::to_string(mesh.triangle_count()) +
                         " triangles");
}

}  // namespace

PartitionMetrics evaluate_partition(const Mesh& mesh, const std::vector<int>& candidate,
                                    const std::vector<int>& truth) {
    return evaluate_partition_mean(mesh, candidate, {truth});
}

PartitionMetrics evaluate_partition_mean(const Mesh& mesh, const std::vector<int>& candidate,
                                         const std::vector<std::vector<int>>& truths) {
    if (truths.empty()) throw InputError("evaluation needs at least one ground truth");
    if (mesh.triangle_count() == 0) throw InputError("evaluation needs a mesh with triangles");
    check_triangle_labels(mesh, candidate, "candidate");
    for (const auto& t : truths) check_triangle_labels(mesh, t, "ground truth");

    // The mesh and the candidate are analysed once, whatever the number of truths.
    const MeshEdges edges = build_mesh_edges(mesh);
    const std::vector<double> tri_area = triangle_areas(mesh);
    const double radius = mean_centroid_radius(mesh);
    const Side a = make_side(mesh, edges, tri_area, candidate);

    PartitionMetrics mean;
    double cd_sum = 0;
    int cd_count = 0;
    for (const auto& truth : truths) {
        const Side b = make_side(mesh, edges, tri_area, truth);
        PartitionMetrics m = compare_sides(a, b, tri_area);
        m.cd = detail::cut_discrepancy_from(a.cut, a.dist, b.cut, b.dist, radius);
        if (!std::isnan(m.cd)) {
            cd_sum += m.cd;
            ++cd_count;
        }
        mean.hd += m.hd;
        mean.rm += m.rm;
        mean.rf += m.rf;
        mean.ri += m.ri;
        mean.gce += m.gce;
        mean.lce += m.lce;
    }
    const double n = static_cast<double>(truths.size());
    mean.cd = cd_count > 0 ? cd_sum / cd_count : std::numeric_limits<double>::quiet_NaN();
    mean.hd /= n;
    mean.rm /= n;
    mean.rf /= n;
    mean.ri /= n;
    mean.gce /= n;
    mean.lce /= n;
    return mean;
}

double label_accuracy(const Mesh& mesh, const Labels& candidate, const Labels& truth) {
    if (!candidate.has_names())
        throw InputError("label accuracy needs part names in the candidate");
    if (!truth.has_names()) throw InputError("label accuracy needs part names in the truth");
    const auto check = [&](const Labels& l, const char* what) {
        if (static_cast<int>(l.ids.size()) != mesh.polygon_count)
            throw InputError(std::string(what) + " has " + std::to_string(l.ids.size()) +
                             " labels but the mesh has " + std::to_string(mesh.polygon_count) +
                             " faces");
        for (size_t p = 0; p < l.ids.size(); ++p) {
            const int v = l.ids[p];
            if (v < -1 || v >= static_cast<int>(l.names.size()))
                throw InputError(std::string(what) + " face " + std::to_string(p) +
                                 " has label " + std::to_string(v) + " without a part name");
        }
    };
    check(candidate, "candidate");
    check(truth, "ground truth");

    const std::vector<double> area = polygon_areas(mesh);
    double labelled = 0, correct = 0;
    for (int p = 0; p < mesh.polygon_count; ++p) {
        const int t = truth.ids[p];
        if (t < 0) continue;
        labelled += area[p];
        const int c = candidate.ids[p];
        if (c >= 0 && candidate.names[c] == truth.names[t]) correct += area[p];
    }
    if (labelled <= 0) throw InputError("the ground truth labels no face (or only zero area)");
    return correct / labelled;
}

}  // namespace segtransfer
