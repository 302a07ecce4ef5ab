#include "segtransfer/transfer/association.h"

#include <algorithm>
#include <limits>
#include <string>

namespace segtransfer {

std::vector<double> link_arc_lengths(const Skeleton& skeleton, int link) {
    const auto& nodes = skeleton.links[link].nodes;
    std::vector<double> s(nodes.size(), 0.0);
    for (size_t i = 1; i < nodes.size(); ++i)
        s[i] = s[i - 1] + (skeleton.nodes[nodes[i]].position - skeleton.nodes[nodes[i - 1]].position).norm();
    return s;
}

Vec3 link_point_at(const Skeleton& skeleton, int link, double ratio) {
    const auto& nodes = skeleton.links[link].nodes;
    const std::vector<double> s = link_arc_lengths(skeleton, link);
    if (nodes.size() == 1 || s.back() <= 0.0) return skeleton.nodes[nodes.front()].position;
    const double target = std::clamp(ratio, 0.0, 1.0) * s.back();
    size_t i = std::upper_bound(s.begin(), s.end(), target) - s.begin();
    i = std::clamp<size_t>(i, 1, nodes.size() - 1);
    const double seg = s[i] - s[i - 1];
    const double t = seg > 0 ? (target - s[i - 1]) / seg : 0.0;
    return (1.0 - t) * skeleton.nodes[nodes[i - 1]].position + t * skeleton.nodes[nodes[i]].position;
}

std::vector<LinkPoint> plane_link_crossings(const FittingPlane& plane, const Skeleton& skeleton,
                                            int link) {
    const auto& nodes = skeleton.links[link].nodes;
    const std::vector<double> s = link_arc_lengths(skeleton, link);
    std::vector<LinkPoint> out;
    if (nodes.size() < 2 || s.back() <= 0.0) return out;
    auto height = [&](size_t i) {
        return (skeleton.nodes[nodes[i]].position - plane.centroid).dot(plane.normal);
    };
    double h0 = height(0);
    for (size_t i = 1; i < nodes.size(); ++i) {
        const double h1 = height(i);
        // A segment crosses when the ends are on opposite sides; a node exactly on the plane
        // counts once (for the segment it ends).
        if ((h0 < 0.0 && h1 >= 0.0) || (h0 > 0.0 && h1 <= 0.0) || (i == 1 && h0 == 0.0)) {
            const double t = h0 == h1 ? 0.0 : h0 / (h0 - h1);
            LinkPoint p;
            p.link = link;
            p.position = (1.0 - t) * skeleton.nodes[nodes[i - 1]].position + t * skeleton.nodes[nodes[i]].position;
            p.ratio = (s[i - 1] + t * (s[i] - s[i - 1])) / s.back();
            p.distance = (p.position - plane.centroid).norm();
            out.push_back(p);
        }
        h0 = h1;
    }
    std::sort(out.begin(), out.end(), [](const LinkPoint& a, const LinkPoint& b) { return a.distance < b.distance; });
    return out;
}

LinkPoint nearest_link_point(const Skeleton& skeleton, int link, const Vec3& p) {
    const auto& nodes = skeleton.links[link].nodes;
    const std::vector<double> s = link_arc_lengths(skeleton, link);
    LinkPoint best;
    best.link = link;
    best.position = skeleton.nodes[nodes.front()].position;
    best.distance = (best.position - p).norm();
    for (size_t i = 1; i < nodes.size(); ++i) {
        const Vec3& a = skeleton.nodes[nodes[i - 1]].position;
        const Vec3& b = skeleton.nodes[nodes[i]].position;
        const Vec3 d = b - a;
        const double len2 = d.squaredNorm();
        const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
        const Vec3 q = a + t * d;
        const double dist = (q - p).norm();
        if (dist < best.distance) {
            best.distance = dist;
            best.position = q;
            best.ratio = s.back() > 0 ? (s[i - 1] + t * (s[i] - s[i - 1])) / s.back() : 0.0;
        }
    }
    return best;
}

BoundaryLink locate_on_link(const FittingPlane& plane, const Skeleton& skeleton, int link) {
    BoundaryLink out;
    const std::vector<LinkPoint> crossings = plane_link_crossings(plane, skeleton, link);
    if (!crossings.empty()) {
        out.point = crossings.front();
        out.crossed = true;
        out.crossing_links = 1;
    } else {
        out.point = nearest_link_point(skeleton, link, plane.centroid);
    }
    return out;
}

std::vector<BoundaryLink> associate_boundaries(const std::vector<Boundary>& boundaries,
                                               const Skeleton& skeleton,
                                               const AssociationOptions& options, Report& report) {
    StageTimer timer(report, "transfer.association");
    std::vector<BoundaryLink> out(boundaries.size());
    std::vector<int> usable;
    for (int l = 0; l < static_cast<int>(skeleton.links.size()); ++l)
        if (skeleton.links[l].nodes.size() >= 2 && skeleton.link_length(l) > 0.0) usable.push_back(l);
    if (usable.empty() && !boundaries.empty())
        report.warn("association_no_links", "the skeleton has no link to associate boundaries with",
                    "transfer.association");
    int fallbacks = 0;
    for (size_t b = 0; b < boundaries.size(); ++b) {
        BoundaryLink& r = out[b];
        r.boundary = static_cast<int>(b);
        if (usable.empty()) continue;
        const FittingPlane& plane = boundaries[b].plane;
        const double reach = options.extent_factor * plane.radius;
        LinkPoint best;
        best.distance = std::numeric_limits<double>::infinity();
        for (int l : usable) {
            const std::vector<LinkPoint> c = plane_link_crossings(plane, skeleton, l);
            if (c.empty() || c.front().distance > reach) continue;
            ++r.crossing_links;
            if (c.front().distance < best.distance) best = c.front();
        }
        if (r.crossing_links > 0) {
            r.point = best;
            r.crossed = true;
            continue;
        }
        for (int l : usable) {
            const LinkPoint p = nearest_link_point(skeleton, l, plane.centroid);
            if (p.distance < best.distance) best = p;
        }
        r.point = best;
        ++fallbacks;
        report.warn("association_fallback",
                    "the fitting plane crosses no link within the boundary's extent; the link "
                    "nearest to its centroid is used (link " + std::to_string(best.link) + ")",
                    "boundary " + std::to_string(b));
    }
    report.set_counter("association.fallbacks", fallbacks);
    return out;
}

}  // namespace segtransfer
