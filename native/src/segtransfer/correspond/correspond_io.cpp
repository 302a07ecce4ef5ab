// The correspondence as JSON, node labels from mesh labels and the label-agreement score.

#include "segtransfer/correspond/correspond.h"

#include <algorithm>
#include <map>

namespace segtransfer {

nlohmann::json correspondence_to_json(const Skeleton& source, const Skeleton& target,
                                      const Correspondence& c) {
    nlohmann::json j;
    j["source"] = skeleton_to_json(source);
    j["target"] = skeleton_to_json(target);
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& p : c.node_pairs) pairs.push_back({p[0], p[1]});
    j["node_pairs"] = pairs;
    nlohmann::json keys = nlohmann::json::array();
    for (const auto& p : c.key_pairs)
        keys.push_back({{"source", p.source}, {"target", p.target}, {"cost", p.cost},
                        {"start", p.start}, {"extended", p.extended}});
    j["key_node_pairs"] = keys;
    nlohmann::json links = nlohmann::json::array();
    for (const auto& l : c.link_pairs)
        links.push_back({{"source_links", l.source_links},
                         {"source_forward", l.source_forward},
                         {"target_links", l.target_links},
                         {"target_forward", l.target_forward},
                         {"source_nodes", l.source_nodes},
                         {"target_nodes", l.target_nodes},
                         {"from_pair", l.from_pair},
                         {"to_pair", l.to_pair},
                         {"cost", l.cost},
                         {"angle", l.angle}});
    j["link_pairs"] = links;
    j["source_node_match"] = c.source_node_match;
    j["target_node_match"] = c.target_node_match;
    j["source_link_match"] = c.source_link_match;
    j["target_link_match"] = c.target_link_match;
    j["unmatched"] = {{"source_nodes", c.unmatched_source_nodes},
                      {"target_nodes", c.unmatched_target_nodes},
                      {"source_links", c.unmatched_source_links},
                      {"target_links", c.unmatched_target_links}};
    j["costs"] = {{"node", c.node_costs},
                  {"link", c.link_costs},
                  {"max_node", c.max_node_cost},
                  {"max_link", c.max_link_cost},
                  {"log10_leaf", c.log10_leaf_cost}};
    j["tree_nodes_explored"] = c.tree_nodes_explored;
    j["leaves"] = c.leaves;
    j["unique_leaves"] = c.unique_leaves;
    j["start_pairs"] = c.start_pairs;
    j["stopped_early"] = c.stopped_early;
    j["seconds"] = c.seconds;
    return j;
}

namespace {

// The label with the most votes (the smallest label on a tie); -1 for none.
int top_vote(const std::map<int, int>& m) {
    int best = -1, count = 0;
    for (const auto& [label, n] : m)
        if (n > count) best = label, count = n;
    return best;
}

// Per mesh vertex: the label of most of its triangles (-1 where none of them is labelled).
std::vector<int> majority_vertex_labels(const Mesh& mesh, const std::vector<int>& triangle_labels) {
    std::vector<std::map<int, int>> votes(mesh.vertex_count());
    for (int t = 0; t < mesh.triangle_count() && t < static_cast<int>(triangle_labels.size()); ++t)
        if (triangle_labels[t] >= 0)
            for (int v : mesh.triangles[t]) ++votes[v][triangle_labels[t]];
    std::vector<int> vertex_label(mesh.vertex_count(), -1);
    for (int v = 0; v < mesh.vertex_count(); ++v) vertex_label[v] = top_vote(votes[v]);
    return vertex_label;
}

}  // namespace

std::vector<int> majority_node_labels(const Skeleton& skeleton, const Mesh& mesh,
                                      const std::vector<int>& triangle_labels, NodeVertices which) {
    const std::vector<int> vertex_label = majority_vertex_labels(mesh, triangle_labels);
    std::vector<int> out(skeleton.node_count(), -1);
    for (int n = 0; n < skeleton.node_count(); ++n) {
        std::map<int, int> m;
        for (int v : skeleton.vertices_of(n, which))
            if (v >= 0 && v < mesh.vertex_count() && vertex_label[v] >= 0) ++m[vertex_label[v]];
        out[n] = top_vote(m);
    }
    return out;
}

CorrespondenceScore score_correspondence(const Skeleton& source, const Skeleton& target,
                                         const Correspondence& c,
                                         const std::vector<int>& source_node_labels,
                                         const std::vector<int>& target_node_labels) {
    (void)target;
    std::vector<double> weight(source.node_count(), 0.0);
    for (int a = 0; a < source.node_count(); ++a)
        for (int b : source.node_neighbors[a])
            weight[a] += 0.5 * (source.nodes[a].position - source.nodes[b].position).norm();
    double labelled = 0.0, matched = 0.0, agree = 0.0;
    for (int a = 0; a < source.node_count(); ++a) {
        if (a >= static_cast<int>(source_node_labels.size()) || source_node_labels[a] < 0) continue;
        labelled += weight[a];
        const int b = a < static_cast<int>(c.source_node_match.size()) ? c.source_node_match[a] : -1;
        if (b < 0) continue;
        matched += weight[a];
        if (b < static_cast<int>(target_node_labels.size()) && target_node_labels[b] == source_node_labels[a])
            agree += weight[a];
    }
    CorrespondenceScore s;
    s.matched_fraction = labelled > 0.0 ? matched / labelled : 0.0;
    s.agreement = matched > 0.0 ? agree / matched : 0.0;
    return s;
}

}  // namespace segtransfer
