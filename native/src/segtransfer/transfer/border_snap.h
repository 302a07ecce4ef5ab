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

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace segtransfer {

struct BorderSnapOptions {
    bool enabled = true;          //!< snap the borders of the skeleton chain's result (`skeleton`, `auto`'s skeleton candidate; off: as the chain gave them; `nearest`'s are never snapped: on generated figures whose parts do not end at creases it cost the hole defect 0.02)
    double band = 0.5;            //!< a border may move up to this x its radius (its length / 2 pi, at most the smaller part's sqrt(area / pi)) either way
    double convex_factor = 0.1;   //!< a convex edge's angular distance counts this much of a concave one's (Katz and Tal's eta)
    double stay_weight = 1.0;     //!< weight of the cost of moving a triangle from its part (its area x its distance from the border / the band's half-width squared) against the cut's capacities
    double source_tolerance = 1.0;  //!< a pair of parts is snapped on the targets only when snapping the source's own labels moves at most this share of the smaller part's area between the two (the source draws that border at a crease); 1 (the default since stop 36): every pair; lower it to keep borders the source's labeller drew away from creases where the chain puts them
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(BorderSnapOptions, enabled, band, convex_factor,
                                                stay_weight, source_tolerance)

//! A pair of labels (smaller first).
using LabelPair = std::pair<int, int>;

//! Throws InputError naming the option when one is out of its range.
void check_border_snap_options(const BorderSnapOptions& options);

//! The labels (one per triangle of `mesh`, -1 = unlabelled and left alone) with every border
//! between two labels moved by a minimum cut inside its band (above). The pairs are snapped one
//! after another in label order, each on the labels the earlier ones left; a pair whose band
//! leaves no triangle of one of its parts outside it is left as it is, and so is every pair not
//! in `only` when it is given. `moved`, when given, gets per pair the area moved between its two
//! parts / the smaller part's area. Counters border_snap.pairs, border_snap.moved_area_share.
//! Throws InputError for bad options or labels not one per triangle.
std::vector<int> snap_borders(const Mesh& mesh, const MeshTopology& topology,
                              std::vector<int> labels, const BorderSnapOptions& options,
                              Report& report, const std::set<LabelPair>* only = nullptr,
                              std::map<LabelPair, double>* moved = nullptr);

//! The pairs of the source's parts whose border snapping leaves in place (moved share at most
//! options.source_tolerance, above): the pairs snap_borders may move on the targets. Report data
//! `border_snap_source`: per pair of part names, the moved share and whether it is snapped.
std::set<LabelPair> source_snap_pairs(const Mesh& source, const std::vector<int>& triangle_labels,
                                      const std::vector<std::string>& names,
                                      const BorderSnapOptions& options, Report& report);

}  // namespace segtransfer
