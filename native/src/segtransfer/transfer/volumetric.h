#pragma once
//! \file volumetric.h
//! Volumetric analysis along skeleton links (thesis 5.3): the MSP gradient profile of a link,
//! Gaussian smoothing, local maxima, fuzzy regions cut by max-flow (eq. 5.1) into MSP-gradient
//! boundaries; order-preserving matching of source and target MSP-gradient boundaries (eq. 5.2)
//! and the link ratio of a target boundary inferred from the matched ones.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/boundaries.h"

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

namespace segtransfer {

struct VolumetricOptions {
    double smoothing_sigma = 0.05;  //!< Gaussian sigma of the profile smoothing / link length (the thesis gives no value)
    double min_prominence = 0.1;    //!< a local maximum must rise this fraction of the smoothed profile's range above the lower of the two minima separating it from higher ground (else noise)
    double end_margin = 0.05;       //!< maxima within this link ratio of either end are ignored (the junction areas)
    double epsilon = 0.001;         //!< epsilon of eq. 5.1: keeps the capacity finite where the MSP gradient is 0
    int max_fuzzy_nodes = 24;       //!< most link nodes added on each side of a maximum while growing its fuzzy region to a ring
    double alpha = 1.0;             //!< alpha of eq. 5.2: weight of the squared link-ratio difference
    double beta = 1.0;              //!< beta of eq. 5.2: weight of the squared MSP-gradient difference
    double skip_cost = 1e6;         //!< cost of leaving a boundary unmatched (large: as many pairs as possible, as in the thesis)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(VolumetricOptions, smoothing_sigma, min_prominence,
                                                end_margin, epsilon, max_fuzzy_nodes, alpha, beta,
                                                skip_cost)

//! MSP gradient along one link, one sample per link node.
struct LinkProfile {
    std::vector<double> ratio;     //!< link ratio of each node
    std::vector<double> value;     //!< mean MSP gradient of the vertices that collapsed into the node (interpolated for nodes with none)
    std::vector<double> smoothed;  //!< Gaussian-smoothed value
    std::vector<int> maxima;       //!< positions along the link (node order) of the kept local maxima
};

//! The profile of `link`; `msp_gradient` has one value per mesh vertex.
LinkProfile msp_gradient_profile(const Skeleton& skeleton, const std::vector<double>& msp_gradient,
                                 int link, const VolumetricOptions& options);

//! One MSP-gradient boundary: the min cut of a fuzzy region.
struct MspBoundary {
    int link = -1;
    int peak = -1;               //!< position along the link of the maximum it came from
    double ratio = 0.0;          //!< LR of its fitting plane's crossing with the link (5.2 method)
    double msp_gradient = 0.0;   //!< mean MSP gradient of its vertices
    std::vector<int> loop;       //!< the cut as a vertex loop (consecutive vertices share an edge) where it is one simple loop, else its vertices
    bool simple_loop = false;    //!< whether `loop` is one closed edge loop
    FittingPlane plane;          //!< fitted to the cut edges
};

//! Every MSP-gradient boundary of a link, ordered by ratio. A maximum whose fuzzy region does not
//! become a ring within `max_fuzzy_nodes` is skipped (warning volumetric_no_ring, where
//! "link <l> node <i>"). Report: seconds "transfer.volumetric"; counter volumetric.boundaries.
std::vector<MspBoundary> find_msp_boundaries(const Mesh& mesh, const MeshTopology& topology,
                                             const std::vector<double>& msp_gradient,
                                             const Skeleton& skeleton, int link,
                                             const VolumetricOptions& options, Report& report);

//! Eq. 5.2 for one pair.
double boundary_pair_cost(const MspBoundary& s, const MspBoundary& t, const VolumetricOptions& options);

//! One-to-one, order-preserving matching (both lists sorted by ratio) minimising the summed
//! eq. 5.2 cost plus `skip_cost` per unmatched boundary, by dynamic programming. Pairs
//! (source index, target index), increasing in both.
std::vector<std::pair<int, int>> match_msp_boundaries(const std::vector<MspBoundary>& source,
                                                      const std::vector<MspBoundary>& target,
                                                      const VolumetricOptions& options);

//! The target link ratio of a source boundary at `source_ratio` (thesis 5.3, figure 5.3): the
//! nearest matched MSP-gradient boundaries below and above it (else the link ends 0 and 1) and
//! their partners on the target give the same proportion.
double infer_target_ratio(double source_ratio, const std::vector<MspBoundary>& source,
                          const std::vector<MspBoundary>& target,
                          const std::vector<std::pair<int, int>>& matches);

}  // namespace segtransfer
