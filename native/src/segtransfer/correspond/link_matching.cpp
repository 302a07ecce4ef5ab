// Link correspondence at a node pair (thesis 4.3.2): local link vectors cut at the inscribed
// ball, the best rotation by shape matching, the angle cost and C_link (eqs. 4.4-4.6), only
// over correspondences that respect the link clusters, reflections rejected.

#include "segtransfer/correspond/internal.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace segtransfer::correspond_detail {

void cluster_ball(const SkeletonGraph& g, const std::vector<int>& cluster, Eigen::Vector3d& origin,
                  double& radius) {
    origin.setZero();
    radius = 0.0;
    for (int c : cluster) {
        origin += g.s->nodes[c].position;
        radius += g.s->nodes[c].radius;
    }
    origin /= static_cast<double>(std::max<size_t>(1, cluster.size()));
    radius /= static_cast<double>(std::max<size_t>(1, cluster.size()));
}

Eigen::Vector3d local_vector(const SkeletonGraph& g, const HalfLink& h,
                             const Eigen::Vector3d& origin, double radius) {
    const std::vector<int> c = g.chain(h);
    Eigen::Vector3d point = g.s->nodes[c.back()].position;
    Eigen::Vector3d prev = origin;
    for (int n : c) {
        const Eigen::Vector3d& p = g.s->nodes[n].position;
        const double d = (p - origin).norm();
        if (d >= radius) {
            // Where the segment prev -> p crosses the sphere (prev is inside it).
            const Eigen::Vector3d dir = p - prev;
            const double a = dir.squaredNorm();
            const Eigen::Vector3d o = prev - origin;
            const double b = 2.0 * o.dot(dir), cc = o.squaredNorm() - radius * radius;
            const double disc = std::max(0.0, b * b - 4.0 * a * cc);
            const double t = a > 0.0 ? std::clamp((-b + std::sqrt(disc)) / (2.0 * a), 0.0, 1.0) : 1.0;
            point = prev + t * dir;
            break;
        }
        prev = p;
    }
    Eigen::Vector3d v = point - origin;
    if (v.norm() < 1e-12) {
        // A link that never leaves the ball and ends where it starts: its mean direction.
        v.setZero();
        for (int n : c) v += g.s->nodes[n].position - origin;
    }
    const double len = v.norm();
    return len > 1e-12 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::Zero();
}

bool fit_rotation(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                  const Eigen::Matrix3d& apq_extra, double planar_tolerance,
                  Eigen::Matrix3d& rotation) {
    Eigen::Matrix3d apq = apq_extra;
    for (size_t i = 0; i < p.size(); ++i) apq += p[i] * q[i].transpose();
    // Polar decomposition A_pq = R S through the SVD: R = U V^T.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(apq, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
    const Eigen::Vector3d sigma = svd.singularValues();
    rotation = u * v.transpose();
    if (rotation.determinant() >= 0.0) return true;
    // det < 0: a reflection. With vectors spread in 3-D it is a mirrored (left/right swapped)
    // correspondence and is rejected; with coplanar vectors the sign of the third axis is
    // arbitrary, so take the nearest proper rotation (Kabsch).
    if (sigma[0] > 0.0 && sigma[2] > planar_tolerance * sigma[0]) return false;
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = -1.0;
    rotation = u * d * v.transpose();
    return true;
}

double angle_cost(const Eigen::Vector3d& p, const Eigen::Vector3d& rq) {
    if (p.squaredNorm() == 0.0 || rq.squaredNorm() == 0.0) return 0.5;
    return std::acos(std::clamp(p.dot(rq), -1.0, 1.0)) / M_PI;  // eq. 4.4
}

namespace {

bool grouped(const std::vector<int>& cluster, int i) {
    return std::count(cluster.begin(), cluster.end(), cluster[i]) >= 2;
}

}  // namespace

std::vector<Assignment> match_links(const LinkSide& s, const LinkSide& t,
                                    const CorrespondOptions& options, const Eigen::Matrix3d* prior,
                                    bool& fallback, bool& truncated) {
    fallback = false;
    truncated = false;
    const bool source_small = s.links.size() <= t.links.size();
    const LinkSide& x = source_small ? s : t;  // every link of x gets a partner in y
    const LinkSide& y = source_small ? t : s;
    const int nx = static_cast<int>(x.links.size()), ny = static_cast<int>(y.links.size());
    std::vector<Assignment> out;
    if (nx == 0) return out;

    // Where the two sides' clusters have different sizes (a limb left its group on one side),
    // the clustering does not say which links go together, and with cluster_violation > 0 every
    // correspondence is compared, those that break the clusters at (1 + cluster_violation) x
    // their cost. Else (or with cluster_violation 0) only those that keep the clusters.
    auto sizes = [](const std::vector<int>& cluster) {
        std::map<int, int> count;
        for (int c : cluster) ++count[c];
        std::vector<int> out;
        for (const auto& [c, n] : count) out.push_back(n);
        std::sort(out.begin(), out.end());
        return out;
    };
    const bool soft = options.cluster_violation > 0.0 && sizes(x.cluster) != sizes(y.cluster);
    // Does x's link i going to y's link j keep the clusters, given the partners of x's links < i?
    auto respects = [&](const std::vector<int>& xy, int i, int j) {
        if (grouped(x.cluster, i) != grouped(y.cluster, j)) return false;
        for (int h = 0; h < i; ++h)
            if ((x.cluster[h] == x.cluster[i]) != (y.cluster[xy[h]] == y.cluster[j])) return false;
        return true;
    };
    std::vector<Eigen::Vector3d> p, q;  // source vectors, target vectors
    auto evaluate = [&](const std::vector<int>& xy, bool allow_reflection) {
        p.clear();
        q.clear();
        if (s.has_in && t.has_in) p.push_back(s.in_vector), q.push_back(t.in_vector);
        for (int i = 0; i < nx; ++i) {
            const Eigen::Vector3d& a = x.vectors[i];
            const Eigen::Vector3d& b = y.vectors[xy[i]];
            p.push_back(source_small ? a : b);
            q.push_back(source_small ? b : a);
        }
        // The prior enters A_pq as pairs (R_prior e_i, e_i): sum_i R_prior e_i e_i^T = R_prior.
        const Eigen::Matrix3d extra =
            prior ? Eigen::Matrix3d(options.orientation_prior * static_cast<double>(p.size()) * *prior)
                  : Eigen::Matrix3d::Zero();
        Eigen::Matrix3d r;
        if (!fit_rotation(p, q, extra, allow_reflection ? 2.0 : options.planar_tolerance, r)) return;
        Assignment a;
        a.map.assign(s.links.size(), -1);
        a.angles.assign(s.links.size(), 0.0);
        std::vector<double> gs, gt;
        std::vector<char> y_used(ny, 0);
        for (int i = 0; i < nx; ++i) {
            const int si = source_small ? i : xy[i], ti = source_small ? xy[i] : i;
            a.map[si] = ti;
            y_used[xy[i]] = 1;
            gs.push_back(s.sizes[si]);
            gt.push_back(t.sizes[ti]);
        }
        // Unmatched links of the larger side count in full (the tail of eq. 4.3).
        for (int j = 0; j < ny; ++j)
            if (!y_used[j]) (source_small ? gt : gs).push_back(y.sizes[j]), (source_small ? gs : gt).push_back(0.0);
        double volume = 0.0;
        for (int i = 0; i < nx; ++i) {
            const Eigen::VectorXd& da = x.descriptors[i];
            const Eigen::VectorXd& db = y.descriptors[xy[i]];
            const double norm = 0.5 * (da.norm() + db.norm());
            volume += norm > 0.0 ? (da - db).norm() / norm : 0.0;
        }
        a.c_volume = volume / nx;
        a.rotation = r;
        double spatial = 0.0;
        size_t k = 0;
        if (s.has_in && t.has_in) {
            const double ang = angle_cost(p[0], r * q[0]);
            spatial += ang * ang;
            k = 1;
        }
        for (int i = 0; i < nx; ++i, ++k) {
            const double ang = angle_cost(p[k], r * q[k]);
            spatial += ang * ang;  // eq. 4.5
            a.angles[source_small ? i : xy[i]] = ang;
        }
        a.c_struct = struct_cost(gs, gt, options.epsilon);
        a.c_spatial = spatial;
        // eq. 4.6, times a volume term (ours): matched links should have alike MSP profiles.
        a.cost = a.c_struct * a.c_spatial * (1.0 + options.volume_weight * a.c_volume);
        for (int i = 0; i < nx && a.respects_clusters; ++i) a.respects_clusters = respects(xy, i, xy[i]);
        out.push_back(std::move(a));
    };

    std::vector<int> xy(nx, -1);
    std::vector<char> used(ny, 0);
    long enumerated = 0;
    std::function<void(int, bool, bool)> enumerate = [&](int i, bool respect, bool allow_reflection) {
        if (enumerated >= options.max_link_assignments) {
            truncated = true;
            return;
        }
        if (i == nx) {
            ++enumerated;
            evaluate(xy, allow_reflection);
            return;
        }
        for (int j = 0; j < ny; ++j) {
            if (used[j]) continue;
            if (respect && !respects(xy, i, j)) continue;
            used[j] = 1;
            xy[i] = j;
            enumerate(i + 1, respect, allow_reflection);
            used[j] = 0;
        }
    };
    // Many links (an octopus' centre): rather than all n! correspondences, seed rotations from
    // two of the largest links' partners, assign the rest greedily by angle, refit (ours).
    double permutations = 1.0;
    for (int i = 0; i < nx; ++i) permutations *= ny - i;
    if (permutations > options.max_exhaustive_assignments) {
        std::vector<int> by_size(nx);
        for (int i = 0; i < nx; ++i) by_size[i] = i;
        std::sort(by_size.begin(), by_size.end(),
                  [&](int a, int b) { return x.sizes[a] > x.sizes[b]; });
        const int i0 = by_size[0], i1 = nx > 1 ? by_size[1] : -1;
        std::set<std::vector<int>> seen;
        for (int j = 0; j < ny; ++j)
            for (int k = 0; k < ny; ++k) {
                if (i1 < 0 ? k > 0 : k == j) continue;
                std::vector<Eigen::Vector3d> pp, qq;  // x vectors, y vectors
                if (s.has_in && t.has_in) {
                    pp.push_back(source_small ? s.in_vector : t.in_vector);
                    qq.push_back(source_small ? t.in_vector : s.in_vector);
                }
                pp.push_back(x.vectors[i0]), qq.push_back(y.vectors[j]);
                if (i1 >= 0) pp.push_back(x.vectors[i1]), qq.push_back(y.vectors[k]);
                Eigen::Matrix3d r;  // maps y vectors onto x vectors
                fit_rotation(pp, qq, Eigen::Matrix3d::Zero(), 2.0, r);
                std::vector<std::pair<double, std::pair<int, int>>> pairs;
                for (int a = 0; a < nx; ++a)
                    for (int b = 0; b < ny; ++b)
                        pairs.push_back({angle_cost(x.vectors[a], r * y.vectors[b]), {a, b}});
                std::sort(pairs.begin(), pairs.end());
                std::vector<int> map(nx, -1);
                std::vector<char> taken(ny, 0);
                for (const auto& [ang, ab] : pairs)
                    if (map[ab.first] < 0 && !taken[ab.second]) map[ab.first] = ab.second, taken[ab.second] = 1;
                if (seen.insert(map).second) evaluate(map, false);
            }
        if (out.empty())
            for (const auto& map : seen) evaluate(map, true);
        std::sort(out.begin(), out.end(),
                  [](const Assignment& a, const Assignment& b) { return a.cost < b.cost; });
        return out;
    }
    enumerate(0, !soft, false);
    fallback = std::none_of(out.begin(), out.end(), [](const Assignment& a) { return a.respects_clusters; });
    if (soft && !fallback)
        for (Assignment& a : out)
            if (!a.respects_clusters) a.cost *= 1.0 + options.cluster_violation, a.surcharged = true;
    if (out.empty()) {
        enumerated = 0;
        enumerate(0, false, false);
    }
    if (out.empty()) {  // a mirror-image skeleton: every correspondence is a reflection
        enumerated = 0;
        enumerate(0, false, true);
    }
    std::sort(out.begin(), out.end(),
              [](const Assignment& a, const Assignment& b) { return a.cost < b.cost; });
    return out;
}

}  // namespace segtransfer::correspond_detail
