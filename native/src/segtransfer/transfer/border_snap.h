#pragma once
//! \file border_snap.h
//! Border snapping: each border between two parts of a target's labels may move, inside a band
//! about it, onto the cheapest cut there by a minimum cut whose capacities favour concave edges
//! (the minima rule: people cut shapes along creases and at narrow places; Katz and Tal 2003,
//! "Hierarchical mesh decomposition using fuzzy clustering and cuts") against a cost for every
//! triangle moved from its part, growing with its distance from the border (docs/stages/
//! transfer.md, "Border snapping").

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct BorderSnapOptions {
    bool enabled = false;         //!< snap the skeleton method's borders (off: the labels as carried)
    double band = 0.5;            //!< a border may move up to this x its radius (its length / 2 pi, at most the smaller part's sqrt(area / pi)) either way
    double convex_factor = 0.1;   //!< a convex edge's angular distance counts this much of a concave one's (Katz and Tal's eta)
    double stay_weight = 1.0;     //!< weight of the cost of moving a triangle from its part (its area x its distance from the border / the band's half-width squared) against the cut's capacities
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(BorderSnapOptions, enabled, band, convex_factor,
                                                stay_weight)

//! The labels (one per triangle of `mesh`, -1 = unlabelled and left alone) with every border
//! between two labels moved by a minimum cut inside its band (above). The pairs are snapped one
//! after another in label order, each on the labels the earlier ones left; a pair whose band
//! leaves no triangle of one of its parts outside it is left as it is. Counters
//! border_snap.pairs, border_snap.moved_area_share. Throws InputError for bad options or labels
//! not one per triangle.
std::vector<int> snap_borders(const Mesh& mesh, const MeshTopology& topology,
                              std::vector<int> labels, const BorderSnapOptions& options,
                              Report& report);

}  // namespace segtransfer
