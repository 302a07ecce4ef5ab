// Link clustering at a node (thesis 4.3.1): volume descriptors and average-linkage
// hierarchical clustering on their L2 distance.

#include "segtransfer/correspond/internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace segtransfer::correspond_detail {

Eigen::VectorXd volume_descriptor(const SkeletonGraph& g, const std::vector<int>& cluster,
                                  const HalfLink& h, int k) {
    k = std::max(1, k);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(k);
    // The longest path behind h: to the key node farthest along the links (a shortest-path
    // tree, so loops do not make it ill-defined).
    const Reach reach = reach_through(g, cluster, h, std::vector<char>(g.node_count(), 0));
    std::vector<HalfLink> path{h};
    if (!reach.order.empty()) {
        int far = reach.order.front();
        for (int n : reach.order)
            if (reach.distance[n] > reach.distance[far]) far = n;
        path = reach.path_to(far);
        if (path.empty()) path = {h};
    }
    std::vector<int> nodes;
    for (const HalfLink& e : path) {
        const std::vector<int> c = g.chain(e);
        nodes.insert(nodes.end(), c.begin() + (nodes.empty() ? 0 : 1), c.end());
    }
    if (nodes.empty()) return d;
    std::vector<double> at(nodes.size(), 0.0);
    for (size_t i = 1; i < nodes.size(); ++i)
        at[i] = at[i - 1] + (g.s->nodes[nodes[i]].position - g.s->nodes[nodes[i - 1]].position).norm();
    const double length = at.back();
    std::vector<double> sum(k, 0.0);
    std::vector<int> count(k, 0);
    for (size_t i = 0; i < nodes.size(); ++i) {
        const int piece = length > 0.0 ? std::min(k - 1, static_cast<int>(at[i] / length * k)) : 0;
        sum[piece] += g.node_msp[nodes[i]];
        ++count[piece];
    }
    for (int p = 0; p < k; ++p) {
        if (count[p] > 0) {
            d[p] = sum[p] / count[p];
            continue;
        }
        // A piece with no node (a long edge): the node nearest to the piece's middle.
        const double mid = (p + 0.5) / k * length;
        size_t best = 0;
        for (size_t i = 1; i < nodes.size(); ++i)
            if (std::abs(at[i] - mid) < std::abs(at[best] - mid)) best = i;
        d[p] = g.node_msp[nodes[best]];
    }
    return d;
}

std::vector<int> cluster_links(const std::vector<Eigen::VectorXd>& descriptors, double threshold) {
    const int n = static_cast<int>(descriptors.size());
    std::vector<std::vector<int>> clusters(n);
    for (int i = 0; i < n; ++i) clusters[i] = {i};
    auto linkage = [&](const std::vector<int>& a, const std::vector<int>& b) {
        double dist = 0.0, norm = 0.0;
        for (int i : a)
            for (int j : b) {
                dist += (descriptors[i] - descriptors[j]).norm();
                norm += 0.5 * (descriptors[i].norm() + descriptors[j].norm());
            }
        return norm > 0.0 ? dist / norm : 0.0;  // relative: MSP scales with the mesh
    };
    while (clusters.size() > 1) {
        double best = std::numeric_limits<double>::infinity();
        size_t bi = 0, bj = 0;
        for (size_t i = 0; i < clusters.size(); ++i)
            for (size_t j = i + 1; j < clusters.size(); ++j) {
                const double d = linkage(clusters[i], clusters[j]);
                if (d < best) best = d, bi = i, bj = j;
            }
        if (!(best <= threshold)) break;
        clusters[bi].insert(clusters[bi].end(), clusters[bj].begin(), clusters[bj].end());
        clusters.erase(clusters.begin() + static_cast<long>(bj));
    }
    std::vector<int> id(n, -1);
    for (size_t c = 0; c < clusters.size(); ++c)
        for (int i : clusters[c]) id[i] = static_cast<int>(c);
    return id;
}

}  // namespace segtransfer::correspond_detail
