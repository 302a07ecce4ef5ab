#pragma once
//! \file metrics.h
//! The segmentation metrics of Chen et al. 2009 ("A Benchmark for 3D Mesh Segmentation"),
//! computed as the benchmark's own evaluation code does, and label accuracy by part name.

#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"

#include <vector>

namespace segtransfer {

//! All errors: lower is better. Values for one candidate against one ground truth.
struct PartitionMetrics {
    double cd = 0;   //!< Cut Discrepancy (normalised by the mean centroid radius)
    double hd = 0;   //!< Hamming distance, mean of rm and rf
    double rm = 0;   //!< Hamming missing rate
    double rf = 0;   //!< Hamming false-alarm rate
    double ri = 0;   //!< Rand Index error, 1 - RI over face pairs
    double gce = 0;  //!< Global Consistency Error
    double lce = 0;  //!< Local Consistency Error
};

//! Candidate and truth are per triangle of `mesh` (segment ids; a segment is a connected region
//! of equal id, so one id covering two regions is two segments).
PartitionMetrics evaluate_partition(const Mesh& mesh, const std::vector<int>& candidate,
                                    const std::vector<int>& truth);

//! Mean of evaluate_partition over several truths.
PartitionMetrics evaluate_partition_mean(const Mesh& mesh, const std::vector<int>& candidate,
                                         const std::vector<std::vector<int>>& truths);

//! Area-weighted share of labelled truth polygons whose candidate part name equals the truth's.
//! Both are per polygon of `mesh` and must have names.
double label_accuracy(const Mesh& mesh, const Labels& candidate, const Labels& truth);

}  // namespace segtransfer
