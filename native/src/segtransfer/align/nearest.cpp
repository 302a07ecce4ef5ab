#include "segtransfer/align/nearest.h"

#include "segtransfer/align/internal.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace segtransfer {

using align_detail::Frame;
using align_detail::IcpResult;
using align_detail::PointTree;
using align_detail::SurfaceIndex;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void check_options(const AlignOptions& options) {
    if (options.samples < 1)
        throw InputError("option 'align.samples' must be at least 1, got " +
                         std::to_string(options.samples));
    if (options.icp_iterations < 0)
        throw InputError("option 'align.icp_iterations' must not be negative, got " +
                         std::to_string(options.icp_iterations));
    if (!(options.icp_tolerance >= 0.0))
        throw InputError("option 'align.icp_tolerance' must not be negative");
}

std::vector<Vec3> samples_in_frame(const Mesh& mesh, const Frame& frame, const AlignOptions& o) {
    std::vector<Vec3> samples = sample_surface(mesh, o.samples, o.seed);
    for (Vec3& s : samples) s = frame.to_frame(s);
    return samples;
}

}  // namespace

struct NearestSource::Impl {
    AlignOptions options;
    std::vector<Vec3> positions;                // the source's own copy (the index points here)
    std::vector<std::array<int, 3>> triangles;
    std::vector<int> labels;                    // per source triangle
    Frame frame;
    std::unique_ptr<PointTree> samples;         // in the source's normalised frame
    std::unique_ptr<SurfaceIndex> labelled;     // labelled triangles, source coordinates
};

NearestSource::NearestSource(const Mesh& source, const std::vector<int>& triangle_labels,
                             const AlignOptions& options)
    : impl_(std::make_unique<Impl>()) {
    check_options(options);
    if (triangle_labels.size() != source.triangles.size())
        throw InputError("source labels: " + std::to_string(triangle_labels.size()) +
                         " values for " + std::to_string(source.triangles.size()) +
                         " source triangles");
    Impl& m = *impl_;
    m.options = options;
    m.frame = align_detail::compute_frame(source, "source");
    m.positions = source.positions;
    m.triangles = source.triangles;
    m.labels = triangle_labels;
    m.samples = std::make_unique<PointTree>(samples_in_frame(source, m.frame, options));

    // Unlabelled triangles stay out of the closest-point structure, so a target face near one
    // takes the nearest labelled part instead of "unassigned".
    std::vector<int> ids;
    ids.reserve(triangle_labels.size());
    for (int t = 0; t < source.triangle_count(); ++t)
        if (triangle_labels[t] >= 0) ids.push_back(t);
    if (ids.empty()) throw InputError("source has no labelled faces");
    m.labelled = std::make_unique<SurfaceIndex>(m.positions, m.triangles, std::move(ids));
}

NearestSource::~NearestSource() = default;

RigidAlignment NearestSource::align(const Mesh& target, const Progress& progress,
                                    Report& report) const {
    const auto start = std::chrono::steady_clock::now();
    progress.check();
    const Impl& m = *impl_;
    const Frame frame = align_detail::compute_frame(target, "target");
    const PointTree target_samples(samples_in_frame(target, frame, m.options));

    // Every candidate is independent; the caller may run targets in parallel too, and TBB
    // composes the two levels on one pool. Cancellation is polled per candidate.
    const auto& rotations = axis_rotations();
    std::array<IcpResult, 24> results;
    tbb::parallel_for(0, 24, [&](int k) {
        if (progress.cancelled()) return;
        results[k] = align_detail::run_icp(*m.samples, target_samples, rotations[k],
                                           m.options.icp_iterations, m.options.icp_tolerance);
    });
    progress.check();

    int best = 0;  // smallest chamfer; ties go to the lower index (deterministic)
    for (int k = 1; k < 24; ++k)
        if (results[k].chamfer < results[best].chamfer) best = k;
    const IcpResult& r = results[best];

    // Normalised frames: z = At^T (x_t - ct) / rt, y = R z + t, x_s = cs + rs As y.
    RigidAlignment alignment;
    alignment.scale = m.frame.radius / frame.radius;
    alignment.rotation = m.frame.axes * r.rotation * frame.axes.transpose();
    alignment.translation = m.frame.centroid + m.frame.radius * (m.frame.axes * r.translation) -
                            alignment.scale * (alignment.rotation * frame.centroid);
    alignment.chamfer = r.chamfer;
    alignment.rotation_index = best;

    if (r.hit_limit) {
        std::ostringstream message;
        message << "ICP stopped at its bound of " << m.options.icp_iterations
                << " iterations before converging for the chosen rotation " << best
                << " (chamfer " << r.chamfer << "); the alignment may be imprecise";
        report.warn("icp_iteration_limit", message.str(), "target");
    }
    report.data()["align"] = {{"rotation_index", best},
                              {"chamfer", r.chamfer},
                              {"scale", alignment.scale},
                              {"icp_iterations", r.iterations}};
    report.add_seconds("align", seconds_since(start));
    progress.report(1.0, "align");
    return alignment;
}

std::vector<int> NearestSource::transfer(const Mesh& target, const RigidAlignment& alignment,
                                         const Progress& progress, Report& report) const {
    const auto start = std::chrono::steady_clock::now();
    progress.check();
    align_detail::check_triangle_indices(target, "target");
    const Impl& m = *impl_;
    const Eigen::Matrix3d sr = alignment.scale * alignment.rotation;
    std::vector<int> labels(target.triangles.size(), kUnassigned);
    tbb::parallel_for(tbb::blocked_range<int>(0, target.triangle_count(), 1024),
                      [&](const tbb::blocked_range<int>& range) {
                          if (progress.cancelled()) return;
                          for (int t = range.begin(); t < range.end(); ++t) {
                              const Vec3 x = sr * triangle_centroid(target, t) +
                                             alignment.translation;
                              labels[t] = m.labels[m.labelled->closest(x).triangle];
                          }
                      });
    progress.check();
    report.add_seconds("nearest", seconds_since(start));
    return labels;
}

int NearestSource::closest_labelled_triangle(const Vec3& point, Vec3* closest) const {
    const SurfaceIndex::Hit hit = impl_->labelled->closest(point);
    if (closest) *closest = hit.point;
    return hit.triangle;
}

}  // namespace segtransfer
