#include "segtransfer/transfer/skeleton_method.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"

#include <algorithm>
#include <deque>
#include <map>

namespace segtransfer {

AnalysedMesh analyse_mesh(const Mesh& mesh, const AnalysisOptions& analysis,
                          const SkeletonOptions& skeleton, const Progress& progress, Report& report) {
    AnalysedMesh out;
    out.functions = analyse_surface(mesh, analysis, progress, report);
    progress.check();
    out.skeleton = extract_skeleton(mesh, out.functions, skeleton, progress, report);
    return out;
}

namespace {

// Unlabelled target nodes take the label of the nearest labelled node along the skeleton
// (breadth-first by hops; ties go to the first reached, which is deterministic).
int propagate_node_labels(const Skeleton& skeleton, std::vector<int>& labels) {
    std::deque<int> queue;
    for (int n = 0; n < skeleton.node_count(); ++n)
        if (labels[n] >= 0) queue.push_back(n);
    int filled = 0;
    while (!queue.empty()) {
        const int n = queue.front();
        queue.pop_front();
        for (int m : skeleton.node_neighbors[n]) {
            if (labels[m] >= 0) continue;
            labels[m] = labels[n];
            ++filled;
            queue.push_back(m);
        }
    }
    return filled;
}

// Majority of the three corner labels; where all differ, the first corner's.
std::vector<int> triangle_labels_from_vertices(const Mesh& mesh, const std::vector<int>& vertex) {
    std::vector<int> out(mesh.triangles.size(), kUnassigned);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const auto& f = mesh.triangles[t];
        const int a = vertex[f[0]], b = vertex[f[1]], c = vertex[f[2]];
        out[t] = (b == c) ? b : a;
    }
    return out;
}

// Passes of an area-weighted majority filter over edge-adjacent triangles: removes the jagged
// single-triangle teeth that node ownership leaves along part borders.
void smooth_labels(const Mesh& mesh, const MeshTopology& topo, std::vector<int>& labels, int rounds) {
    const auto areas = triangle_areas(mesh);
    for (int round = 0; round < rounds; ++round) {
        std::vector<int> next = labels;
        int changed = 0;
        for (int t = 0; t < mesh.triangle_count(); ++t) {
            std::map<int, double> votes;
            votes[labels[t]] += areas[t];
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u >= 0) votes[labels[u]] += areas[u];
            }
            int best = labels[t];
            double best_area = votes[best];
            for (const auto& [label, area] : votes)
                if (area > best_area) {
                    best = label;
                    best_area = area;
                }
            if (best != labels[t]) {
                next[t] = best;
                ++changed;
            }
        }
        labels.swap(next);
        if (changed == 0) break;
    }
}

}  // namespace

std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report) {
    (void)source;
    const Skeleton& ts = target_analysis.skeleton;
    const Correspondence c = match_skeletons(source_analysis.skeleton, source_analysis.functions,
                                             ts, target_analysis.functions, correspond, progress,
                                             report);
    StageTimer timer(report, "transfer");
    std::vector<int> node_labels(ts.nodes.size(), kUnassigned);
    int matched = 0;
    for (int n = 0; n < ts.node_count(); ++n) {
        const int s = c.target_node_match[n];
        if (s >= 0 && s < static_cast<int>(source_node_labels.size())) {
            node_labels[n] = source_node_labels[s];
            if (node_labels[n] >= 0) ++matched;
        }
    }
    if (matched == 0)
        throw InputError("the skeleton correspondence matched no labelled part of the source");
    const int propagated = propagate_node_labels(ts, node_labels);
    std::vector<int> vertex_labels(target.positions.size(), kUnassigned);
    for (int v = 0; v < target.vertex_count(); ++v) {
        const int n = ts.vertex_node[v];
        if (n >= 0) vertex_labels[v] = node_labels[n];
    }
    auto labels = triangle_labels_from_vertices(target, vertex_labels);
    smooth_labels(target, target_analysis.functions.topology, labels, options.smoothing_rounds);
    report.data()["skeleton_transfer"] = {
        {"target_nodes", ts.node_count()},
        {"target_nodes_matched", matched},
        {"target_nodes_propagated", propagated},
        {"tree_nodes_explored", c.tree_nodes_explored},
        {"stopped_early", c.stopped_early},
        {"log10_leaf_cost", c.log10_leaf_cost},
        {"unmatched_source_links", c.unmatched_source_links.size()},
        {"unmatched_target_links", c.unmatched_target_links.size()}};
    return labels;
}

}  // namespace segtransfer
