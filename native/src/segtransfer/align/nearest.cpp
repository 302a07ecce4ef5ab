#include "segtransfer/align/nearest.h"

#include "segtransfer/align/internal.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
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
    if (options.coarse_samples < 1)
        throw InputError("option 'align.coarse_samples' must be at least 1, got " +
                         std::to_string(options.coarse_samples));
    if (options.refine_candidates < 1 || options.refine_candidates > 24)
        throw InputError("option 'align.refine_candidates' must be in 1..24, got " +
                         std::to_string(options.refine_candidates));
}

// Screening the 24 rotations needs only a rough fit: a loose tolerance and a short bound.
constexpr int kScreenIterations = 15;
constexpr double kScreenTolerance = 1e-4;

align_detail::Samples samples_in_frame(const Mesh& mesh, const Frame& frame,
                                       const AlignOptions& o) {
    align_detail::Samples samples = align_detail::sample_surface_with_normals(mesh, o.samples, o.seed);
    for (Vec3& p : samples.points) p = frame.to_frame(p);
    for (Vec3& n : samples.normals) n = frame.axes.transpose() * n;
    return samples;
}

// Every k-th sample: the samples are stratified along the area CDF, so this is still spread
// over the whole surface.
align_detail::Samples coarse_subset(const align_detail::Samples& all, int count) {
    const std::size_t stride = std::max<std::size_t>(1, all.points.size() / std::max(count, 1));
    align_detail::Samples out;
    for (std::size_t i = 0; i < all.points.size(); i += stride) {
        out.points.push_back(all.points[i]);
        out.normals.push_back(all.normals[i]);
    }
    return out;
}

}  // namespace

struct NearestSource::Impl {
    AlignOptions options;
    std::vector<Vec3> positions;                // the source's own copy (the index points here)
    std::vector<std::array<int, 3>> triangles;
    std::vector<int> labels;                    // per source triangle
    Frame frame;
    std::unique_ptr<PointTree> samples;         // in the source's normalised frame
    std::unique_ptr<PointTree> coarse;          // every k-th of them, for screening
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
    align_detail::Samples samples = samples_in_frame(source, m.frame, options);
    m.coarse = std::make_unique<PointTree>(coarse_subset(samples, options.coarse_samples));
    m.samples = std::make_unique<PointTree>(std::move(samples));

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
    return align_candidates(target, progress, report).front();
}

std::vector<RigidAlignment> NearestSource::align_candidates(const Mesh& target,
                                                            const Progress& progress,
                                                            Report& report) const {
    const auto start = std::chrono::steady_clock::now();
    progress.check();
    const Impl& m = *impl_;
    const Frame frame = align_detail::compute_frame(target, "target");
    align_detail::Samples samples = samples_in_frame(target, frame, m.options);
    const PointTree target_coarse(coarse_subset(samples, m.options.coarse_samples));
    const PointTree target_samples(std::move(samples));

    // 1. Screen all 24 rotations with point-to-point ICP (wide basin) on the coarse samples.
    // 2. Refine the best few with point-to-plane ICP (fast local convergence) on all samples.
    // The candidates are independent; the caller may run targets in parallel too, and TBB
    // composes both levels on one pool. Cancellation is polled per candidate.
    const auto& rotations = axis_rotations();
    const int screen_iterations = std::min(m.options.icp_iterations, kScreenIterations);
    const double screen_tolerance = std::max(m.options.icp_tolerance, kScreenTolerance);
    std::array<IcpResult, 24> screened;
    tbb::parallel_for(0, 24, [&](int k) {
        if (progress.cancelled()) return;
        IcpResult initial;
        initial.rotation = rotations[k];
        screened[k] = align_detail::run_icp(*m.coarse, target_coarse, initial, screen_iterations,
                                            screen_tolerance, align_detail::IcpMetric::point_to_point);
    });
    progress.check();
    std::array<int, 24> order;
    for (int k = 0; k < 24; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return screened[a].chamfer < screened[b].chamfer; });

    const int refine = std::clamp(m.options.refine_candidates, 1, 24);
    std::vector<IcpResult> refined(refine);
    tbb::parallel_for(0, refine, [&](int i) {
        if (progress.cancelled()) return;
        refined[i] = align_detail::run_icp(*m.samples, target_samples, screened[order[i]],
                                           m.options.icp_iterations, m.options.icp_tolerance,
                                           align_detail::IcpMetric::point_to_plane);
    });
    progress.check();

    // Smallest chamfer first; ties go to the lower rotation index (deterministic).
    std::vector<int> ranked(refine);
    for (int i = 0; i < refine; ++i) ranked[i] = i;
    std::sort(ranked.begin(), ranked.end(), [&](int a, int b) {
        if (refined[a].chamfer != refined[b].chamfer) return refined[a].chamfer < refined[b].chamfer;
        return order[a] < order[b];
    });
    std::vector<RigidAlignment> candidates;
    for (int i : ranked) {
        const IcpResult& c = refined[i];
        // Normalised frames: z = At^T (x_t - ct) / rt, y = R z + t, x_s = cs + rs As y.
        RigidAlignment a;
        a.scale = m.frame.radius / frame.radius;
        a.rotation = m.frame.axes * c.rotation * frame.axes.transpose();
        a.translation = m.frame.centroid + m.frame.radius * (m.frame.axes * c.translation) -
                        a.scale * (a.rotation * frame.centroid);
        a.chamfer = c.chamfer;
        a.rotation_index = order[i];
        candidates.push_back(a);
    }
    const int winner = ranked.front();
    const int best = order[winner];
    const IcpResult& r = refined[winner];
    const RigidAlignment& alignment = candidates.front();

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
    return candidates;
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
                          // Neighbouring target triangles have nearby answers: the last
                          // one bounds the next search.
                          int hint = -1;
                          for (int t = range.begin(); t < range.end(); ++t) {
                              const Vec3 x = sr * triangle_centroid(target, t) +
                                             alignment.translation;
                              hint = m.labelled->closest(x, hint).triangle;
                              labels[t] = m.labels[hint];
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
