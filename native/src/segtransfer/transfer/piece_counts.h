#pragma once
//! \file piece_counts.h
//! How many pieces each part has, and a repair of a labelling whose counts differ from the
//! source's. A skeleton correspondence that takes one of a plier's jaws for a handle leaves the
//! target with three handles and one jaw where the source has two of each; the part areas and
//! thicknesses (thickness.h) then say which of the three handles is the jaw. A piece is a
//! face-connected region of one part (eval/metrics.h connected_segments).

#include "segtransfer/core/mesh.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/auto_method.h"

#include <nlohmann/json.hpp>

#include <map>
#include <vector>

namespace segtransfer {

//! Part -> number of its pieces of at least `min_share` of the mesh's area (smaller pieces are
//! label speckle or eyes and buttons, and are not counted). Unlabelled triangles (-1) are left
//! out.
std::map<int, int> part_piece_counts(const Mesh& mesh, const MeshEdges& edges,
                                     const std::vector<int>& triangle_labels, double min_share);

//! Per triangle, the skeleton link its vertices' nodes mostly lie on (two or three of its
//! vertices, else its first vertex's), -1 where that is a junction node, which several links
//! share. A label piece that runs over several links (a jaw and the handle beyond the pivot,
//! both labelled handle) is split by them into candidate pieces for repair_piece_counts.
std::vector<int> triangle_links(const Mesh& mesh, const Skeleton& skeleton);

//! One change made by repair_piece_counts: a piece given another part, or two pieces of
//! different parts exchanging them.
struct PieceMove {
    int from = -1, to = -1;     //!< the part it had and the part it was given (a swap: the two parts)
    double area_share = 0.0;    //!< its share of the mesh's area (a swap: of both pieces)
    double before = 0.0;        //!< `distance` of the labels before the change
    double after = 0.0;         //!< ... and after it
    bool swap = false;          //!< two pieces exchanged their parts
};

struct PieceRepairOptions {
    double min_share = 0.01;  //!< pieces under this share of the mesh's area are neither counted nor moved
    double min_gain = 0.02;   //!< least drop of the distance for a change
    bool swaps = false;       //!< also try two pieces of different parts exchanging them
    int max_rounds = 8;       //!< at most this many changes
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PieceRepairOptions, min_share, min_gain, swaps,
                                                max_rounds)

//! Each round tries every candidate piece (a face-connected region of one part and one of
//! `triangle_regions`, e.g. triangle_links; empty: the label pieces themselves) of at least
//! `min_share` of the area: given to every part that has fewer counted pieces than
//! `source_counts` says, when that brings the counts nearer the source's (sum over parts of
//! |count - source count|), and (`swaps`) exchanged with every piece of another part, when the
//! counts get no farther. A move must bring both parts' area shares nearer `source_shares`
//! (the piece is what the one has too much of and the other too little), a swap must take
//! neither farther. The change that lowers `distance` (of the whole labelling) most is
//! made if it lowers it by at least `min_gain`; rounds end when none does, or after
//! `max_rounds`. Returns the changes made, in order.
std::vector<PieceMove> repair_piece_counts(
    const Mesh& mesh, const MeshEdges& edges, std::vector<int>& triangle_labels,
    const std::vector<int>& triangle_regions, const std::map<int, int>& source_counts,
    const AreaShares& source_shares, const LabelFarness& distance,
    const PieceRepairOptions& options);

}  // namespace segtransfer
