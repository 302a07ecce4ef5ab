#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/skeleton/skeleton.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace segtransfer {

std::vector<int> Skeleton::links_at(int node) const {
    std::vector<int> out;
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
        const auto& n = links[l].nodes;
        if (!n.empty() && (n.front() == node || n.back() == node)) out.push_back(l);
    }
    return out;
}

double Skeleton::link_length(int link) const {
    const auto& n = links[link].nodes;
    double s = 0.0;
    for (size_t i = 1; i < n.size(); ++i) s += (nodes[n[i]].position - nodes[n[i - 1]].position).norm();
    return s;
}

int Skeleton::component_count() const {
    std::vector<int> parent(nodes.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    int count = node_count();
    for (int a = 0; a < node_count(); ++a)
        for (int b : node_neighbors[a]) {
            const int ra = find(a), rb = find(b);
            if (ra != rb) parent[ra] = rb, --count;
        }
    return count;
}

int Skeleton::loop_count() const {
    long edges = 0;
    for (const auto& nb : node_neighbors) edges += static_cast<long>(nb.size());
    return static_cast<int>(edges / 2 - node_count() + component_count());
}

int Skeleton::collapsed_into(int v) const {
    const std::vector<int>& owner = collapse_node.empty() ? vertex_node : collapse_node;
    return v >= 0 && v < static_cast<int>(owner.size()) ? owner[v] : -1;
}

nlohmann::json skeleton_to_json(const Skeleton& s) {
    nlohmann::json nodes = nlohmann::json::array();
    for (int i = 0; i < s.node_count(); ++i) {
        const SkeletonNode& n = s.nodes[i];
        nodes.push_back({{"position", {n.position.x(), n.position.y(), n.position.z()}},
                         {"radius", n.radius},
                         {"vertices", n.vertices}});
        if (!s.collapsed.empty()) nodes.back()["collapsed_vertices"] = s.collapsed[i];
    }
    nlohmann::json links = nlohmann::json::array();
    for (const auto& l : s.links) links.push_back({{"nodes", l.nodes}});
    return {{"nodes", std::move(nodes)}, {"links", std::move(links)}};
}

Skeleton skeleton_from_json(const nlohmann::json& j) {
    Skeleton s;
    try {
        if (!j.is_object() || !j.contains("nodes") || !j.contains("links"))
            throw InputError("skeleton JSON needs \"nodes\" and \"links\"");
        int max_vertex = -1;
        std::vector<std::vector<int>> collapsed;  // "collapsed_vertices", where given
        bool any_collapsed = false;
        for (const auto& jn : j.at("nodes")) {
            SkeletonNode n;
            const auto& p = jn.at("position");
            if (!p.is_array() || p.size() != 3) throw InputError("skeleton JSON: a position needs 3 numbers");
            n.position = Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
            n.radius = jn.value("radius", 0.0);
            n.vertices = jn.value("vertices", std::vector<int>{});
            for (int v : n.vertices) {
                if (v < 0) throw InputError("skeleton JSON: negative vertex index");
                max_vertex = std::max(max_vertex, v);
            }
            any_collapsed = any_collapsed || jn.contains("collapsed_vertices");
            collapsed.push_back(jn.value("collapsed_vertices", std::vector<int>{}));
            s.nodes.push_back(std::move(n));
        }
        s.node_neighbors.resize(s.nodes.size());
        for (const auto& jl : j.at("links")) {
            SkeletonLink l;
            l.nodes = jl.at("nodes").get<std::vector<int>>();
            for (size_t i = 0; i < l.nodes.size(); ++i) {
                if (l.nodes[i] < 0 || l.nodes[i] >= s.node_count())
                    throw InputError("skeleton JSON: link node " + std::to_string(l.nodes[i]) +
                                     " out of range");
                if (i > 0 && l.nodes[i] != l.nodes[i - 1]) {
                    s.node_neighbors[l.nodes[i]].push_back(l.nodes[i - 1]);
                    s.node_neighbors[l.nodes[i - 1]].push_back(l.nodes[i]);
                }
            }
            s.links.push_back(std::move(l));
        }
        for (auto& nb : s.node_neighbors) {
            std::sort(nb.begin(), nb.end());
            nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
        }
        // Mesh vertex -> node, from each node's list; a vertex in two lists is an error.
        auto node_of_vertex = [&](const auto& list_of, const std::string& twice) {
            std::vector<int> node(max_vertex + 1, -1);
            for (int n = 0; n < s.node_count(); ++n)
                for (int v : list_of(n)) {
                    if (v < 0 || v > max_vertex)
                        throw InputError("skeleton JSON: vertex " + std::to_string(v) +
                                         " is owned by no node");
                    if (node[v] >= 0)
                        throw InputError("skeleton JSON: vertex " + std::to_string(v) + twice);
                    node[v] = n;
                }
            return node;
        };
        using List = const std::vector<int>&;
        s.vertex_node = node_of_vertex([&](int n) -> List { return s.nodes[n].vertices; },
                                       " has two nodes");
        if (any_collapsed) {
            s.collapse_node = node_of_vertex([&](int n) -> List { return collapsed[n]; },
                                             " collapsed into two nodes");
            for (auto& c : collapsed) std::sort(c.begin(), c.end());
            s.collapsed = std::move(collapsed);
        }
    } catch (const nlohmann::json::exception& e) {
        throw InputError(std::string("skeleton JSON: ") + e.what());
    }
    return s;
}

void write_skeleton_obj(const std::string& path, const Skeleton& s) {
    std::ostringstream out;
    out.precision(9);
    out << "# segtransfer skeleton: " << s.node_count() << " nodes, " << s.links.size() << " links\n";
    for (const auto& n : s.nodes)
        out << "v " << n.position.x() << ' ' << n.position.y() << ' ' << n.position.z() << '\n';
    for (const auto& l : s.links) {
        if (l.nodes.size() < 2) continue;
        out << 'l';
        for (int n : l.nodes) out << ' ' << n + 1;
        out << '\n';
    }
    write_text_file_atomic(path, out.str());
}

}  // namespace segtransfer
