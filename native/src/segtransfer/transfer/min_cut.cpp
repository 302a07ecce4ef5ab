#include "segtransfer/transfer/min_cut.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>

namespace segtransfer {

namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using FlowGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<boost::vertex_color_t, boost::default_color_type,
                    boost::property<boost::vertex_distance_t, long,
                                    boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>,
    boost::property<boost::edge_capacity_t, double,
                    boost::property<boost::edge_residual_capacity_t, double,
                                    boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;

}  // namespace

std::vector<bool> min_cut_source_side(const CutGraph& graph) {
    const int m = graph.node_count;
    FlowGraph g(m + 2);
    const int src = m, snk = m + 1;
    auto cap = boost::get(boost::edge_capacity, g);
    auto rev = boost::get(boost::edge_reverse, g);
    auto add = [&](int a, int b, double c_ab, double c_ba) {
        const auto e = boost::add_edge(a, b, g).first;
        const auto r = boost::add_edge(b, a, g).first;
        cap[e] = c_ab;
        cap[r] = c_ba;
        rev[e] = r;
        rev[r] = e;
    };
    for (size_t i = 0; i < graph.links.size(); ++i)
        add(graph.links[i][0], graph.links[i][1], graph.capacities[i], graph.capacities[i]);
    for (int v = 0; v < m; ++v) {
        if (graph.to_source[v] > 0) add(src, v, graph.to_source[v], 0.0);
        if (graph.to_sink[v] > 0) add(v, snk, graph.to_sink[v], 0.0);
    }
    boost::boykov_kolmogorov_max_flow(g, src, snk);
    auto color = boost::get(boost::vertex_color, g);
    const auto black = boost::color_traits<boost::default_color_type>::black();
    std::vector<bool> side(m);
    for (int v = 0; v < m; ++v) side[v] = color[v] == black;
    return side;
}

}  // namespace segtransfer
