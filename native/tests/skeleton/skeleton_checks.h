#pragma once
// Checks of a skeleton against what a person would accept: ownership, inside-ness, terminals at
// the extremities of a generated shape or of a labelled benchmark mesh.

#include "fixtures/shapes.h"
#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/skeleton/skeleton.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace segtransfer::test {

struct SkeletonSummary {
    int nodes = 0, junctions = 0, terminals = 0, loops = 0, links = 0;
};

inline SkeletonSummary summarise(const Skeleton& s) {
    SkeletonSummary out;
    out.nodes = s.node_count();
    out.links = static_cast<int>(s.links.size());
    for (int n = 0; n < s.node_count(); ++n) {
        out.junctions += s.is_junction(n);
        out.terminals += s.is_terminal(n);
    }
    out.loops = s.loop_count();
    return out;
}

inline bool every_vertex_owned_once(const Skeleton& s, int vertex_count) {
    std::vector<int> count(vertex_count, 0);
    for (const auto& n : s.nodes)
        for (int v : n.vertices) {
            if (v < 0 || v >= vertex_count) return false;
            ++count[v];
        }
    return std::all_of(count.begin(), count.end(), [](int c) { return c == 1; });
}

// Generalised winding number (sum of solid angles / 4 pi): about 1 inside a closed mesh.
inline double winding_number(const Mesh& m, const Vec3& p) {
    double total = 0.0;
    for (const auto& t : m.triangles) {
        const Vec3 a = m.positions[t[0]] - p, b = m.positions[t[1]] - p, c = m.positions[t[2]] - p;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        const double num = a.dot(b.cross(c));
        const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        total += 2.0 * std::atan2(num, den);
    }
    return total / (4.0 * M_PI);
}

inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Ericson, Real-Time Collision Detection 5.1.5.
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return (p - a).norm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return (p - b).norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return (p - c).norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

inline double surface_distance(const Mesh& m, const Vec3& p) {
    double best = 1e300;
    for (const auto& t : m.triangles)
        best = std::min(best, point_triangle_distance(p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]));
    return best;
}

// Share of nodes inside the mesh whose distance to the surface is within [0.5, 1.5] x radius.
inline double inside_fraction(const Skeleton& s, const Mesh& m, std::string* worst = nullptr) {
    int good = 0;
    for (int n = 0; n < s.node_count(); ++n) {
        const auto& node = s.nodes[n];
        const bool inside = winding_number(m, node.position) > 0.5;
        const double d = surface_distance(m, node.position);
        const bool ok = inside && d >= 0.5 * node.radius && d <= 1.5 * node.radius;
        good += ok;
        if (!ok && worst) {
            std::ostringstream o;
            o << " node " << n << (inside ? " in" : " OUT") << " d/r=" << d / std::max(node.radius, 1e-300);
            if (worst->size() < 400) *worst += o.str();
        }
    }
    return s.node_count() ? double(good) / s.node_count() : 0.0;
}

// Label (per triangle) that most of a node's vertices carry; a vertex takes the label of the
// first of its triangles.
inline std::vector<int> node_majority_label(const Skeleton& s, const Mesh& m,
                                            const std::vector<int>& triangle_label) {
    std::vector<int> vertex_label(m.vertex_count(), -1);
    for (int t = 0; t < m.triangle_count(); ++t)
        for (int v : m.triangles[t])
            if (vertex_label[v] < 0) vertex_label[v] = triangle_label[t];
    std::vector<int> out(s.node_count(), -1);
    for (int n = 0; n < s.node_count(); ++n) {
        std::map<int, int> votes;
        for (int v : s.nodes[n].vertices) ++votes[vertex_label[v]];
        int best = -1, best_votes = -1;
        for (auto [l, c] : votes)
            if (c > best_votes) best = l, best_votes = c;
        out[n] = best;
    }
    return out;
}

struct ShapeCheck {
    int extremities_without_terminal = 0;
    int terminals_not_at_extremity = 0;
    double worst_junction_ratio = 0.0;  // distance to the nearest skeleton junction / its radius
    // The junction where the limb's own skeleton branch meets the rest (reached from the
    // limb's node nearest to its joint, towards the parent), measured from the point of the
    // parent's axis nearest to the joint: where a centred curve skeleton branches (a shoulder
    // joint lies on the torso's surface, the arm's branch point on the torso's axis).
    double worst_axis_junction_ratio = 0.0;
    double inside_fraction = 0.0;
    std::string text;
};

// Point nearest to `p` on the bones (stick-figure segments) of `part`.
inline Vec3 nearest_on_axis(const fixtures::Shape& shape, int part, const Vec3& p) {
    Vec3 best = p;
    double best_d = 1e300;
    for (const auto& b : shape.bones) {
        if (b.part != part) continue;
        const Vec3 a = shape.joints[b.from].position, ab = shape.joints[b.to].position - a;
        const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        const Vec3 q = a + t * ab;
        if ((q - p).squaredNorm() < best_d) best_d = (q - p).squaredNorm(), best = q;
    }
    return best;
}

// The junction where the skeleton branch of `j.part` meets the rest: the nearest junction (along
// the skeleton) to the part's node nearest to its joint, through nodes that are not the part's
// descendants (lower limb, hand). `node_part`: each node's majority part. -1 if none.
inline int branch_junction(const Skeleton& s, const fixtures::Shape& shape, const std::vector<int>& node_part,
                           const fixtures::Junction& j) {
    auto below = [&](int q) {  // q is a descendant of j.part
        for (int k = q >= 0 ? shape.parts[q].parent : -1; k >= 0; k = shape.parts[k].parent)
            if (k == j.part) return true;
        return false;
    };
    int start = -1;
    double start_d = 1e300;
    for (int n = 0; n < s.node_count(); ++n)
        if (node_part[n] == j.part && (s.nodes[n].position - j.position).norm() < start_d)
            start_d = (s.nodes[n].position - j.position).norm(), start = n;
    if (start < 0) return -1;
    std::vector<double> dist(s.node_count(), 1e300);
    std::set<std::pair<double, int>> queue{{0.0, start}};
    dist[start] = 0.0;
    while (!queue.empty()) {
        const auto [d, n] = *queue.begin();
        queue.erase(queue.begin());
        if (s.is_junction(n)) return n;
        for (int m : s.node_neighbors[n]) {
            const double e = d + (s.nodes[m].position - s.nodes[n].position).norm();
            if (below(node_part[m]) || e >= dist[m]) continue;
            queue.erase({dist[m], m});
            dist[m] = e;
            queue.insert({e, m});
        }
    }
    return -1;
}

inline ShapeCheck check_against_shape(const Skeleton& s, const SurfaceFunctions&, const Mesh& m,
                                      const fixtures::Shape& shape, bool with_inside = true) {
    ShapeCheck c;
    std::vector<int> triangle_part(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) triangle_part[t] = shape.face_part[m.triangle_polygon[t]];
    const auto part = node_majority_label(s, m, triangle_part);
    std::set<int> extremity_parts;
    for (const auto& e : shape.extremities) extremity_parts.insert(e.part);
    std::set<int> terminal_parts;
    std::ostringstream o;
    for (int n = 0; n < s.node_count(); ++n)
        if (s.is_terminal(n)) {
            terminal_parts.insert(part[n]);
            if (!extremity_parts.count(part[n])) {
                ++c.terminals_not_at_extremity;
                o << " terminal " << n << " in " << (part[n] >= 0 ? shape.parts[part[n]].name : "?");
            }
        }
    for (int p : extremity_parts)
        if (!terminal_parts.count(p)) {
            ++c.extremities_without_terminal;
            o << " no terminal in " << shape.parts[p].name;
        }
    // Junctions where a limb branches off its parent's axis (the parent continues past it).
    for (const auto& j : shape.junctions) {
        int siblings = 0;
        for (const auto& q : shape.parts) siblings += q.parent == j.parent;
        if (siblings < 2) continue;
        double best = 1e300;
        for (int n = 0; n < s.node_count(); ++n)
            if (s.is_junction(n))
                best = std::min(best, (s.nodes[n].position - j.position).norm() / s.nodes[n].radius);
        c.worst_junction_ratio = std::max(c.worst_junction_ratio, best);
        const int branch = branch_junction(s, shape, part, j);
        const double axis_ratio =
            branch < 0 ? std::numeric_limits<double>::infinity()
                       : (s.nodes[branch].position - nearest_on_axis(shape, j.parent, j.position)).norm() /
                             s.nodes[branch].radius;
        if (axis_ratio > 1.0) o << " " << shape.parts[j.part].name << " branches " << axis_ratio << " radii off";
        c.worst_axis_junction_ratio = std::max(c.worst_axis_junction_ratio, axis_ratio);
    }
    std::string worst;
    if (with_inside) c.inside_fraction = inside_fraction(s, m, &worst);
    const auto sum = summarise(s);
    std::ostringstream head;
    head << "nodes " << sum.nodes << " junctions " << sum.junctions << " terminals " << sum.terminals
         << " loops " << sum.loops << " extremities " << extremity_parts.size()
         << " inside " << c.inside_fraction << " worst junction/r " << c.worst_junction_ratio
         << " (from the parent's axis " << c.worst_axis_junction_ratio << ")" << o.str()
         << worst;
    c.text = head.str();
    return c;
}

}  // namespace segtransfer::test
