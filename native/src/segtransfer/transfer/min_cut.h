#pragma once
//! \file min_cut.h
//! A minimum s-t cut on a small graph (Boost.Graph's Boykov-Kolmogorov max-flow), shared by the
//! MSP-gradient boundaries (volumetric.h, eq. 5.1) and the border snapping (border_snap.h).

#include <array>
#include <vector>

namespace segtransfer {

//! Nodes 0..node_count-1; each `links[i]` joins two nodes with capacity `capacities[i]` both
//! ways; `to_source[v]` is paid when v ends on the sink side, `to_sink[v]` when it ends on the
//! source side (both sized node_count, 0 = no tie).
struct CutGraph {
    int node_count = 0;
    std::vector<std::array<int, 2>> links;
    std::vector<double> capacities;
    std::vector<double> to_source;
    std::vector<double> to_sink;
};

//! Per node: true on the source side of a minimum cut (the nodes the source still reaches in the
//! residual graph; the rest, also those the flow leaves undecided, on the sink side).
std::vector<bool> min_cut_source_side(const CutGraph& graph);

}  // namespace segtransfer
