#pragma once
// Hand-built skeletons (stick figures of straight links) with matching per-vertex functions:
// every node owns one "vertex" whose AGD is its distance from the figure's centre (normalised)
// and whose MSP is 2 pi x the node radius. Fast fixtures for the correspondence tests.

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/skeleton/skeleton.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace segtransfer::test {

struct Figure {
    Skeleton skeleton;
    SurfaceFunctions functions;
};

//! One straight limb from point `from` (an existing node index) to `to`, with `steps` segments.
struct Limb {
    int from;
    Vec3 to;
    double radius;
    int steps = 8;
};

//! Builds a figure: `centre` is node 0; limbs are added in order, each ending in a new node
//! (limbs may start at the end node of an earlier limb: index = 1 + limb number).
inline Figure make_figure(const Vec3& centre, double centre_radius, const std::vector<Limb>& limbs,
                          const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
    Figure f;
    Skeleton& s = f.skeleton;
    auto add = [&](const Vec3& p, double r) {
        SkeletonNode n;
        n.position = rotation * p;
        n.radius = r;
        n.vertices = {s.node_count()};
        s.nodes.push_back(n);
        return s.node_count() - 1;
    };
    add(centre, centre_radius);
    std::vector<int> ends{0};
    std::vector<std::vector<int>> chains;
    for (const Limb& l : limbs) {
        const int start = ends[l.from];
        const Vec3 a = rotation.transpose() * s.nodes[start].position;
        std::vector<int> chain{start};
        for (int i = 1; i <= l.steps; ++i)
            chain.push_back(add(a + (l.to - a) * (double(i) / l.steps), l.radius));
        ends.push_back(chain.back());
        chains.push_back(chain);
    }
    // Split chains at nodes where other chains start (junctions in the middle of nothing do not
    // occur here: limbs start at chain ends only).
    for (const auto& c : chains) s.links.push_back({c});
    s.node_neighbors.assign(s.nodes.size(), {});
    for (const auto& l : s.links)
        for (size_t i = 1; i < l.nodes.size(); ++i) {
            s.node_neighbors[l.nodes[i]].push_back(l.nodes[i - 1]);
            s.node_neighbors[l.nodes[i - 1]].push_back(l.nodes[i]);
        }
    for (auto& nb : s.node_neighbors) std::sort(nb.begin(), nb.end());
    // Links must run between key nodes: merge chains that meet at a node of degree 2.
    for (bool merged = true; merged;) {
        merged = false;
        for (size_t i = 0; i < s.links.size() && !merged; ++i)
            for (size_t j = 0; j < s.links.size() && !merged; ++j) {
                if (i == j) continue;
                const int end = s.links[i].nodes.back();
                if (s.links[j].nodes.front() == end && s.node_neighbors[end].size() == 2) {
                    s.links[i].nodes.insert(s.links[i].nodes.end(), s.links[j].nodes.begin() + 1,
                                            s.links[j].nodes.end());
                    s.links.erase(s.links.begin() + static_cast<long>(j));
                    merged = true;
                }
            }
    }
    s.vertex_node.resize(s.nodes.size());
    for (int n = 0; n < s.node_count(); ++n) s.vertex_node[n] = n;
    const int n = s.node_count();
    double far = 0.0;
    for (const auto& node : s.nodes) far = std::max(far, (node.position - s.nodes[0].position).norm());
    f.functions.agd.resize(n);
    f.functions.msp.resize(n);
    for (int i = 0; i < n; ++i) {
        f.functions.agd[i] = (s.nodes[i].position - s.nodes[0].position).norm() / far;
        f.functions.msp[i] = 2.0 * M_PI * s.nodes[i].radius;
    }
    return f;
}

//! A creature: torso along x (chest at node 0), neck + head forward, two arms, two legs at the
//! hip, a tail; `left_arm` scales the left arm, `tail_turn` turns the tail to its left (rad).
inline Figure creature(double left_arm = 1.0, double tail_turn = 0.0, bool tail = true,
                       const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
    std::vector<Limb> limbs = {
        {0, Vec3(-1.0, 0, 0), 0.3},                                      // 1 torso to the hip
        {0, Vec3(0.5, 0, 0.4), 0.2},                                     // 2 neck + head
        {0, Vec3(0.2, 0.9 * left_arm, -0.5 * left_arm), 0.1, 8},         // 3 left arm
        {0, Vec3(0.2, -0.9, -0.5), 0.1},                                 // 4 right arm
        {1, Vec3(-1.1, 0.4, -1.0), 0.12},                                // 5 left leg
        {1, Vec3(-1.1, -0.4, -1.0), 0.12},                               // 6 right leg
    };
    if (tail)
        limbs.push_back({1, Vec3(-1.0 - 0.8 * std::cos(tail_turn), 0.8 * std::sin(tail_turn), 0.3), 0.05});
    return make_figure(Vec3::Zero(), 0.3, limbs, rotation);
}

}  // namespace segtransfer::test
