// The correspondence tree (thesis 4.1, 4.3.3, 4.4): start pairs, depth-first search over partial
// correspondences with a stack of pending node pairs per tree node, next node pairs by node
// clustering or link extension, and the cheapest unique leaf by eq. 4.7.

#include "segtransfer/core/errors.h"
#include "segtransfer/correspond/internal.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>

namespace segtransfer {

using namespace correspond_detail;

namespace {

struct Pending {
    std::vector<int> s, t;  // the node pair (clusters)
    HalfLink s_in, t_in;    // the links the search arrived by, leaving the pair backwards
    bool has_in = false;
    int pair = -1;          // index of the key pair
    bool has_rotation = false;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // of the pair the search came from
};

struct PathMatch {
    std::vector<HalfLink> s_path, t_path;
    int from_pair = -1, to_pair = -1;
    double cost = 0.0, angle = 0.0;
};

// One tree node: a partial correspondence and its stack of node pairs still to process.
struct State {
    std::vector<KeyNodePair> pairs;
    std::vector<PathMatch> paths;
    std::vector<int> s_owner, t_owner;         // node -> key pair, -1
    std::vector<char> s_link_used, t_link_used;  // matched, collapsed or skipped
    std::vector<Pending> stack;
    std::vector<double> node_costs, link_costs;
};

using Clock = std::chrono::steady_clock;

// What the link correspondence at a pending node pair depends on: the two clusters, their links
// still free, the links the search arrived by and the rotation it brings. Sibling branches of the
// tree meet the same node pair in the same situation again and again.
struct ExpandKey {
    std::vector<int> s, t;
    std::vector<int> s_free, t_free;
    std::array<int, 4> in{};
    bool has_rotation = false;
    std::array<double, 9> rotation{};
    bool operator<(const ExpandKey& o) const {
        return std::tie(s, t, s_free, t_free, in, has_rotation, rotation) <
               std::tie(o.s, o.t, o.s_free, o.t_free, o.in, o.has_rotation, o.rotation);
    }
};

// The link sides and link correspondences of one ExpandKey.
struct Expanded {
    LinkSide s, t;
    std::vector<Assignment> options;
    bool fallback = false, truncated = false;
};

class Search {
public:
    Search(const SkeletonGraph& gs, const SkeletonGraph& gt, const CorrespondOptions& o,
           const Progress& progress, Report& report)
        : gs_(gs), gt_(gt), o_(o), progress_(progress), report_(report),
          td_s_(o.t_d * gs.diagonal), td_t_(o.t_d * gt.diagonal), start_(Clock::now()) {}

    Correspondence run();

private:
    const SkeletonGraph& gs_;
    const SkeletonGraph& gt_;
    const CorrespondOptions& o_;
    const Progress& progress_;
    Report& report_;
    double td_s_, td_t_;
    Clock::time_point start_;
    int tree_nodes_ = 0;
    bool stopped_ = false;
    bool fallback_warned_ = false;
    double max_node_ = 0.0, max_link_ = 0.0;
    std::vector<State> leaves_;
    std::map<ExpandKey, Expanded> expanded_;  // memo of expand's link matching (same results)

    double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
    bool budget_left() {
        if (!stopped_ && (tree_nodes_ >= o_.max_tree_nodes || elapsed() > o_.max_seconds)) {
            stopped_ = true;
            report_.warn("correspond_stopped_early",
                         "the correspondence search reached its bound (" +
                             std::to_string(tree_nodes_) + " tree nodes, " +
                             std::to_string(elapsed()) + " s) and finished without branching");
        }
        return !stopped_;
    }
    State empty_state() const;
    int accept_pair(State& st, std::vector<int> cs, std::vector<int> ct, double cost, bool start,
                    bool extended) const;
    bool cluster_link_pair(const State& st, int id, PathMatch& out) const;
    void next_pair(State& st, const HalfLink& hs, const HalfLink& ht, int from_pair, double cost,
                   double angle, const Eigen::Matrix3d& rotation);
    const Expanded& link_options(const State& st, const Pending& p);
    void expand(State st, std::vector<State>& dfs);
    Correspondence result(const State& st) const;
};

std::vector<char> owned_mask(const std::vector<int>& owner) {
    std::vector<char> m(owner.size(), 0);
    for (size_t i = 0; i < owner.size(); ++i) m[i] = owner[i] >= 0;
    return m;
}

HalfLink reversed(const HalfLink& h) { return {h.link, !h.forward, h.far, h.from}; }

State Search::empty_state() const {
    State st;
    st.s_owner.assign(gs_.node_count(), -1);
    st.t_owner.assign(gt_.node_count(), -1);
    st.s_link_used.assign(gs_.link_length.size(), 0);
    st.t_link_used.assign(gt_.link_length.size(), 0);
    return st;
}

int Search::accept_pair(State& st, std::vector<int> cs, std::vector<int> ct, double cost,
                        bool start, bool extended) const {
    const int id = static_cast<int>(st.pairs.size());
    for (int n : cs) st.s_owner[n] = id;
    for (int n : ct) st.t_owner[n] = id;
    // Links inside a cluster are collapsed into the virtual node: unmatched (4.3.3).
    for (const HalfLink& h : internal_links(gs_, cs)) st.s_link_used[h.link] = 1;
    for (const HalfLink& h : internal_links(gt_, ct)) st.t_link_used[h.link] = 1;
    KeyNodePair p;
    p.source = std::move(cs);
    p.target = std::move(ct);
    p.cost = cost;
    p.start = start;
    p.extended = extended;
    st.pairs.push_back(std::move(p));
    st.node_costs.push_back(cost);
    return id;
}

bool has_free_links(const SkeletonGraph& g, const std::vector<int>& cluster,
                    const std::vector<char>& used) {
    for (const HalfLink& h : external_links(g, cluster))
        if (!used[h.link]) return true;
    return false;
}

void Search::next_pair(State& st, const HalfLink& hs, const HalfLink& ht, int from_pair,
                       double cost, double angle, const Eigen::Matrix3d& rotation) {
    st.s_link_used[hs.link] = 1;
    st.t_link_used[ht.link] = 1;
    PathMatch m;
    m.from_pair = from_pair;
    m.cost = cost;
    m.angle = angle;
    m.s_path = {hs};
    m.t_path = {ht};
    const int a = hs.far, b = ht.far;
    if (st.s_owner[a] >= 0 || st.t_owner[b] >= 0) {
        // The link runs into what is already matched (a loop closing): keep the link pair, and
        // its end pair only when both ends were matched to each other.
        if (st.s_owner[a] >= 0 && st.s_owner[a] == st.t_owner[b]) m.to_pair = st.s_owner[a];
        st.paths.push_back(std::move(m));
        return;
    }
    const std::vector<char> bs = owned_mask(st.s_owner), bt = owned_mask(st.t_owner);
    auto try_pair = [&](int u, int v, std::vector<int>& cu, std::vector<int>& cv, double& c) {
        // Node clustering whatever the raw cost (4.3.3), then the raw pair.
        cu = cluster_around(gs_, u, td_s_, o_.t_r, bs);
        cv = cluster_around(gt_, v, td_t_, o_.t_r, bt);
        c = node_cost(gs_, cu, gt_, cv, o_.epsilon);
        if (c < o_.t_n) return true;
        if (cu.size() == 1 && cv.size() == 1) return false;
        cu = {u};
        cv = {v};
        c = node_cost(gs_, cu, gt_, cv, o_.epsilon);
        return c < o_.t_n;
    };
    // Lengths of matched paths over each mesh's scale should agree within max_length_ratio: a
    // link that ends at a junction the other side lacks (a spur at one knee) would otherwise be
    // paired with the whole limb, and every label along it shifted.
    auto lengths_agree = [&](double ls, double lt) {
        if (!(o_.max_length_ratio > 0.0)) return true;
        const double x = ls / gs_.scale, y = lt / gt_.scale;
        return std::max(x, y) <= o_.max_length_ratio * std::min(x, y);
    };
    // Only spurs may be passed for the lengths' sake: every junction on the way has, besides the
    // path, only terminal links shorter than spur_length x its radius and than half the link the
    // path goes on along (a knee's spur, not one of two ears).
    auto spurs_only = [&](const SkeletonGraph& g, const std::vector<HalfLink>& path) {
        for (size_t i = 0; i + 1 < path.size(); ++i) {
            const int j = path[i].far;
            const double spur = std::min(o_.spur_length * g.s->nodes[j].radius,
                                         0.5 * g.link_length[path[i + 1].link]);
            for (const HalfLink& e : g.leaving[j]) {
                if (e.link == path[i].link || e.link == path[i + 1].link) continue;
                if (g.leaving[e.far].size() != 1 || g.link_length[e.link] > spur) return false;
            }
        }
        return true;
    };
    std::vector<int> cu, cv;
    double c = 0.0;
    bool extended = false;
    const bool direct = try_pair(a, b, cu, cv, c);
    if (!direct || !lengths_agree(gs_.link_length[hs.link], gt_.link_length[ht.link])) {
        // Link extension: node pairs of both sub-skeletons by normalised path distance (when the
        // direct pair was acceptable but its lengths disagree, only pairs whose lengths agree;
        // without one the direct pair stands).
        const Reach rs = reach_through(gs_, st.pairs[from_pair].source, hs, bs);
        const Reach rt = reach_through(gt_, st.pairs[from_pair].target, ht, bt);
        std::vector<std::pair<double, std::pair<int, int>>> order;
        for (int u : rs.order)
            for (int v : rt.order)
                if (!(u == a && v == b) && (!direct || lengths_agree(rs.distance[u], rt.distance[v])))
                    order.push_back({rs.distance[u] / gs_.total_length + rt.distance[v] / gt_.total_length, {u, v}});
        std::sort(order.begin(), order.end());
        bool found = false;
        std::vector<int> eu, ev;
        double ec = 0.0;
        const size_t tries = std::min<size_t>(order.size(), 512);
        for (size_t i = 0; i < tries && !found; ++i) {
            const auto [u, v] = order[i].second;
            // The paths are needed up front only to check them for spurs.
            std::vector<HalfLink> ps, pt;
            if (direct) {
                ps = rs.path_to(u), pt = rt.path_to(v);
                if (!(spurs_only(gs_, ps) && spurs_only(gt_, pt))) continue;
            }
            if (try_pair(u, v, eu, ev, ec)) {
                found = true;
                m.s_path = direct ? std::move(ps) : rs.path_to(u);
                m.t_path = direct ? std::move(pt) : rt.path_to(v);
            }
        }
        if (!found && !direct) {
            st.paths.push_back(std::move(m));
            return;
        }
        if (found) {
            cu = std::move(eu), cv = std::move(ev), c = ec;
            extended = true;
            // The nodes passed on the way and their branches stay unmatched.
            auto skip = [](const SkeletonGraph& g, const std::vector<HalfLink>& path,
                           std::vector<char>& used) {
                for (const HalfLink& e : path) used[e.link] = 1;
                for (size_t i = 0; i + 1 < path.size(); ++i)
                    for (const HalfLink& e : g.leaving[path[i].far]) used[e.link] = 1;
            };
            skip(gs_, m.s_path, st.s_link_used);
            skip(gt_, m.t_path, st.t_link_used);
        }
    }
    const int id = accept_pair(st, cu, cv, c, false, extended);
    m.to_pair = id;
    Pending p;
    p.s = st.pairs[id].source;
    p.t = st.pairs[id].target;
    p.s_in = reversed(m.s_path.back());
    p.t_in = reversed(m.t_path.back());
    p.has_in = true;
    p.pair = id;
    p.has_rotation = true;
    p.rotation = rotation;
    st.paths.push_back(std::move(m));
    if (has_free_links(gs_, p.s, st.s_link_used) && has_free_links(gt_, p.t, st.t_link_used))
        st.stack.push_back(std::move(p));
}

// The free links of `cluster` (`all`: its external_links) with their sizes, vectors, descriptors
// and clusters.
LinkSide link_side(const SkeletonGraph& g, const std::vector<int>& cluster,
                   const std::vector<HalfLink>& all, const std::vector<char>& used,
                   const Pending& p, bool source, const CorrespondOptions& o) {
    LinkSide side;
    const std::vector<double> sizes = subskeleton_sizes(g, cluster, all);
    for (size_t i = 0; i < all.size(); ++i) {
        if (used[all[i].link]) continue;
        side.links.push_back(all[i]);
        side.sizes.push_back(sizes[i]);
    }
    Eigen::Vector3d origin;
    double radius = 0.0;
    cluster_ball(g, cluster, origin, radius);
    radius *= o.link_vector_radius;
    std::vector<Eigen::VectorXd> descriptors;
    for (const HalfLink& h : side.links) {
        side.vectors.push_back(local_vector(g, h, origin, radius));
        descriptors.push_back(volume_descriptor(g, cluster, h, o.k) / g.mean_msp);
    }
    side.cluster = cluster_links(descriptors, o.cluster_threshold);
    side.descriptors = std::move(descriptors);
    if (p.has_in) {
        side.has_in = true;
        side.in_vector = local_vector(g, source ? p.s_in : p.t_in, origin, radius);
    }
    return side;
}

const Expanded& Search::link_options(const State& st, const Pending& p) {
    const std::vector<HalfLink> s_all = external_links(gs_, p.s), t_all = external_links(gt_, p.t);
    ExpandKey key;
    key.s = p.s;
    key.t = p.t;
    for (const HalfLink& h : s_all)
        if (!st.s_link_used[h.link]) key.s_free.push_back(h.link);
    for (const HalfLink& h : t_all)
        if (!st.t_link_used[h.link]) key.t_free.push_back(h.link);
    if (p.has_in) key.in = {p.s_in.link, p.s_in.forward, p.t_in.link, p.t_in.forward};
    else key.in = {-1, 0, -1, 0};
    key.has_rotation = p.has_rotation;
    if (p.has_rotation) std::copy(p.rotation.data(), p.rotation.data() + 9, key.rotation.begin());
    auto it = expanded_.find(key);
    if (it != expanded_.end()) return it->second;
    Expanded e;
    e.s = link_side(gs_, p.s, s_all, st.s_link_used, p, true, o_);
    e.t = link_side(gt_, p.t, t_all, st.t_link_used, p, false, o_);
    if (!e.s.links.empty() && !e.t.links.empty())
        e.options = match_links(e.s, e.t, o_, p.has_rotation ? &p.rotation : nullptr, e.fallback,
                                e.truncated);
    return expanded_.emplace(std::move(key), std::move(e)).first->second;
}

void Search::expand(State st, std::vector<State>& dfs) {
    const Pending p = st.stack.back();
    st.stack.pop_back();
    const Expanded& e = link_options(st, p);
    const LinkSide& s = e.s;
    const LinkSide& t = e.t;
    const bool fallback = e.fallback, truncated = e.truncated;
    const std::vector<Assignment>& options = e.options;
    if (truncated && !stopped_) {
        stopped_ = true;
        report_.warn("correspond_stopped_early",
                     "a node pair has more link correspondences than max_link_assignments; "
                     "only the first were compared",
                     "node pair " + std::to_string(p.pair));
    }
    if (fallback && !fallback_warned_) {
        fallback_warned_ = true;
        report_.warn("correspond_cluster_fallback",
                     "no link correspondence respected the link clusters at a node pair; all "
                     "were compared",
                     "node pair " + std::to_string(p.pair));
    }
    if (options.empty()) {  // nothing to match here: the tree node stays as it is
        dfs.push_back(std::move(st));
        return;
    }
    // The normaliser of eq. 4.7 leaves out the correspondences compared at a cluster_violation
    // surcharge: they would only shrink every other pair's normalised link cost.
    for (const Assignment& a : options)
        if (!a.surcharged) max_link_ = std::max(max_link_, a.cost);
    if (std::getenv("ST_CORR_DEBUG")) {
        std::fprintf(stderr, "pair %d (s%d t%d) clusters s:", p.pair, p.s[0], p.t[0]);
        for (int c : s.cluster) std::fprintf(stderr, " %d", c);
        std::fprintf(stderr, " t:");
        for (int c : t.cluster) std::fprintf(stderr, " %d", c);
        std::fprintf(stderr, "\n");
        for (size_t i = 0; i < options.size() && i < 6; ++i) {
            std::fprintf(stderr, "  cost %.5f struct %.4f spatial %.4f vol %.3f map", options[i].cost, options[i].c_struct, options[i].c_spatial, options[i].c_volume);
            for (size_t j = 0; j < s.links.size(); ++j) std::fprintf(stderr, " s%d->t%d", s.links[j].link, options[i].map[j] >= 0 ? t.links[options[i].map[j]].link : -1);
            std::fprintf(stderr, "\n");
        }
    }
    size_t branches = 1;
    while (branches < options.size() && static_cast<int>(branches) < o_.max_branches &&
           options[branches].cost <= options[0].cost * (1.0 + o_.branch_tolerance) &&
           budget_left())
        ++branches;
    // Pushed in reverse so the cheapest is explored first (depth first).
    for (size_t b = branches; b-- > 0;) {
        State child = b == 0 ? std::move(st) : st;
        ++tree_nodes_;
        const Assignment& a = options[b];
        child.link_costs.push_back(a.cost);
        for (size_t i = 0; i < s.links.size(); ++i) {
            if (a.map[i] < 0) continue;
            const HalfLink& hs = s.links[i];
            const HalfLink& ht = t.links[a.map[i]];
            if (child.s_link_used[hs.link] || child.t_link_used[ht.link]) continue;  // taken by an earlier extension
            next_pair(child, hs, ht, p.pair, a.cost, a.angles[i], a.rotation);
        }
        for (double c : child.node_costs) max_node_ = std::max(max_node_, c);
        dfs.push_back(std::move(child));
        if (b == 0) break;
    }
}

std::vector<int> chain_of(const SkeletonGraph& g, const std::vector<HalfLink>& path) {
    std::vector<int> nodes;
    for (const HalfLink& e : path) {
        const std::vector<int> c = g.chain(e);
        nodes.insert(nodes.end(), c.begin() + (nodes.empty() ? 0 : 1), c.end());
    }
    return nodes;
}

std::vector<double> fractions(const Skeleton& s, const std::vector<int>& chain) {
    std::vector<double> at(chain.size(), 0.0);
    for (size_t i = 1; i < chain.size(); ++i)
        at[i] = at[i - 1] + (s.nodes[chain[i]].position - s.nodes[chain[i - 1]].position).norm();
    const double total = at.empty() ? 0.0 : at.back();
    for (double& x : at) x = total > 0.0 ? x / total : 0.0;
    return at;
}

// Where both paths run away from the centre (AGD rising along both by a clear margin), place
// their nodes by AGD instead of by length, so a junction that sits lower on one side does not
// shift the whole limb (ours). AGD is made monotone along the path first.
void agd_positions(const SkeletonGraph& gs, const SkeletonGraph& gt, const std::vector<int>& a,
                   const std::vector<int>& b, std::vector<double>& fa, std::vector<double>& fb) {
    if (a.size() < 2 || b.size() < 2) return;
    auto rise = [](const SkeletonGraph& g, const std::vector<int>& c) {
        return g.node_agd[c.back()] - g.node_agd[c.front()];
    };
    const double ra = rise(gs, a), rb = rise(gt, b);
    if (!(std::abs(ra) > 0.1 && std::abs(rb) > 0.1 && (ra > 0) == (rb > 0))) return;
    auto place = [](const SkeletonGraph& g, const std::vector<int>& c, std::vector<double>& f, bool up) {
        double level = up ? -1e300 : 1e300;
        for (size_t i = 0; i < c.size(); ++i) {
            level = up ? std::max(level, g.node_agd[c[i]]) : std::min(level, g.node_agd[c[i]]);
            f[i] = up ? level : -level;
        }
    };
    place(gs, a, fa, ra > 0);
    place(gt, b, fb, rb > 0);
}

// Warps chain b's positions onto chain a's so that their thickness profiles line up: a dynamic
// time warping of the two node sequences (ends to ends, monotone) whose step cost is `weight` x
// |difference of log(node radius / the path's median radius)| + |difference of length
// fraction|; each node of b then takes the mean position of the nodes of a it is aligned with.
// Where one skeleton's junction sits higher inside the body (legs forking at the waist on one
// side, at the crotch on the other), the drop from body to limb thickness is paired with the
// drop, not the same fraction of the length (ours).
void radius_positions(const Skeleton& s, const Skeleton& t, const std::vector<int>& a,
                      const std::vector<int>& b, const std::vector<double>& fa, std::vector<double>& fb,
                      double weight) {
    const size_t n = a.size(), m = b.size();
    if (n < 3 || m < 3) return;
    auto profile = [](const Skeleton& g, const std::vector<int>& c) {
        std::vector<double> r;
        for (int x : c) r.push_back(std::max(g.nodes[x].radius, 1e-300));
        std::vector<double> sorted = r;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double median = sorted[sorted.size() / 2];
        for (double& x : r) x = std::log(x / median);
        return r;
    };
    const std::vector<double> ra = profile(s, a), rb = profile(t, b);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> d(n * m, inf);
    auto at = [&](size_t i, size_t j) -> double& { return d[i * m + j]; };
    auto step = [&](size_t i, size_t j) { return weight * std::abs(ra[i] - rb[j]) + std::abs(fa[i] - fb[j]); };
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < m; ++j) {
            double best = i == 0 && j == 0 ? 0.0 : inf;
            if (i > 0) best = std::min(best, at(i - 1, j));
            if (j > 0) best = std::min(best, at(i, j - 1));
            if (i > 0 && j > 0) best = std::min(best, at(i - 1, j - 1));
            at(i, j) = best + step(i, j);
        }
    std::vector<double> sum(m, 0.0);
    std::vector<int> count(m, 0);
    size_t i = n - 1, j = m - 1;
    while (true) {
        sum[j] += fa[i], ++count[j];
        if (i == 0 && j == 0) break;
        // Back along the cheapest predecessor (diagonal first on ties).
        double bd = inf;
        int move = 0;
        if (i > 0 && j > 0) bd = at(i - 1, j - 1), move = 0;
        if (i > 0 && at(i - 1, j) < bd) bd = at(i - 1, j), move = 1;
        if (j > 0 && at(i, j - 1) < bd) bd = at(i, j - 1), move = 2;
        if (move == 0) --i, --j;
        else if (move == 1) --i;
        else --j;
    }
    for (size_t k = 0; k < m; ++k) fb[k] = sum[k] / count[k];
}

// For each node of chain a: the node of chain b at the nearest fraction of the path length.
void map_along(const std::vector<int>& a, const std::vector<double>& fa, const std::vector<int>& b,
               const std::vector<double>& fb, std::vector<int>& match, bool a_is_source,
               std::vector<std::array<int, 2>>& pairs) {
    size_t j = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        while (j + 1 < b.size() && std::abs(fb[j + 1] - fa[i]) <= std::abs(fb[j] - fa[i])) ++j;
        if (match[a[i]] < 0) match[a[i]] = b[j];
        pairs.push_back(a_is_source ? std::array<int, 2>{a[i], b[j]} : std::array<int, 2>{b[j], a[i]});
    }
}

// The one link inside each of a cluster pair's two clusters (4.3.3 leaves them unmatched: a
// torso stub between the hip and shoulder junctions of one cluster), as a link pair from the
// pair to itself. Its direction: the links matched at the pair vote for which end of the source
// link corresponds to which end of the target link (the ends their paths leave from or arrive
// at); none or a tie, or not exactly one such link per side: false.
bool Search::cluster_link_pair(const State& st, int id, PathMatch& out) const {
    const KeyNodePair& p = st.pairs[id];
    if (p.source.size() < 2 || p.target.size() < 2) return false;
    const std::vector<HalfLink> ls = internal_links(gs_, p.source), lt = internal_links(gt_, p.target);
    if (ls.size() != 1 || lt.size() != 1) return false;
    const HalfLink hs = ls.front(), ht = lt.front();
    auto vote = [&](int a, int b) {  // +1: a (source) at hs.from with b (target) at ht.from
        const bool sa = a == hs.from, sb = a == hs.far, ta = b == ht.from, tb = b == ht.far;
        return (sa && ta) || (sb && tb) ? 1 : (sa && tb) || (sb && ta) ? -1 : 0;
    };
    int votes = 0;
    for (const PathMatch& m : st.paths) {
        if (m.from_pair == id) votes += vote(m.s_path.front().from, m.t_path.front().from);
        if (m.to_pair == id) votes += vote(m.s_path.back().far, m.t_path.back().far);
    }
    if (votes == 0) return false;
    out.from_pair = id;
    out.to_pair = id;
    out.cost = p.cost;
    out.angle = 0.0;
    out.s_path = {hs};
    out.t_path = {votes > 0 ? ht : reversed(ht)};
    return true;
}

Correspondence Search::result(const State& st) const {
    Correspondence c;
    const Skeleton& s = *gs_.s;
    const Skeleton& t = *gt_.s;
    c.key_pairs = st.pairs;
    c.source_node_match.assign(s.node_count(), -1);
    c.target_node_match.assign(t.node_count(), -1);
    c.source_link_match.assign(s.links.size(), {});
    c.target_link_match.assign(t.links.size(), {});
    for (const KeyNodePair& p : st.pairs) {
        for (int a : p.source)
            for (int b : p.target) c.node_pairs.push_back({a, b});
        for (int a : p.source) c.source_node_match[a] = p.target.front();
        for (int b : p.target) c.target_node_match[b] = p.source.front();
    }
    auto add_pair = [&](const PathMatch& m) {
        LinkPair lp;
        for (const HalfLink& e : m.s_path) lp.source_links.push_back(e.link), lp.source_forward.push_back(e.forward);
        for (const HalfLink& e : m.t_path) lp.target_links.push_back(e.link), lp.target_forward.push_back(e.forward);
        lp.source_nodes = chain_of(gs_, m.s_path);
        lp.target_nodes = chain_of(gt_, m.t_path);
        lp.from_pair = m.from_pair;
        lp.to_pair = m.to_pair;
        lp.cost = m.cost;
        lp.angle = m.angle;
        std::vector<double> fs = fractions(s, lp.source_nodes), ft = fractions(t, lp.target_nodes);
        if (o_.agd_along_links) agd_positions(gs_, gt_, lp.source_nodes, lp.target_nodes, fs, ft);
        else if (o_.radius_along_links > 0.0)
            radius_positions(s, t, lp.source_nodes, lp.target_nodes, fs, ft, o_.radius_along_links);
        map_along(lp.source_nodes, fs, lp.target_nodes, ft, c.source_node_match, true, c.node_pairs);
        map_along(lp.target_nodes, ft, lp.source_nodes, fs, c.target_node_match, false, c.node_pairs);
        for (int a : lp.source_links)
            for (int b : lp.target_links) {
                c.source_link_match[a].push_back(b);
                c.target_link_match[b].push_back(a);
            }
        c.link_pairs.push_back(std::move(lp));
    };
    for (const PathMatch& m : st.paths) add_pair(m);
    if (o_.pair_cluster_links)
        for (int id = 0; id < static_cast<int>(st.pairs.size()); ++id) {
            PathMatch m;
            if (cluster_link_pair(st, id, m)) add_pair(m);
        }
    std::sort(c.node_pairs.begin(), c.node_pairs.end());
    c.node_pairs.erase(std::unique(c.node_pairs.begin(), c.node_pairs.end()), c.node_pairs.end());
    for (auto& v : c.source_link_match) std::sort(v.begin(), v.end()), v.erase(std::unique(v.begin(), v.end()), v.end());
    for (auto& v : c.target_link_match) std::sort(v.begin(), v.end()), v.erase(std::unique(v.begin(), v.end()), v.end());
    for (int n = 0; n < s.node_count(); ++n)
        if (c.source_node_match[n] < 0) c.unmatched_source_nodes.push_back(n);
    for (int n = 0; n < t.node_count(); ++n)
        if (c.target_node_match[n] < 0) c.unmatched_target_nodes.push_back(n);
    for (size_t l = 0; l < s.links.size(); ++l)
        if (c.source_link_match[l].empty()) c.unmatched_source_links.push_back(static_cast<int>(l));
    for (size_t l = 0; l < t.links.size(); ++l)
        if (c.target_link_match[l].empty()) c.unmatched_target_links.push_back(static_cast<int>(l));
    c.node_costs = st.node_costs;
    c.link_costs = st.link_costs;
    return c;
}

// What makes two leaves the same correspondence: the key pairs and the matched paths.
std::vector<int> signature(const State& st) {
    std::vector<std::vector<int>> parts;
    for (const KeyNodePair& p : st.pairs) {
        std::vector<int> v = p.source;
        std::sort(v.begin(), v.end());
        v.push_back(-1);
        std::vector<int> w = p.target;
        std::sort(w.begin(), w.end());
        v.insert(v.end(), w.begin(), w.end());
        v.push_back(-2);
        parts.push_back(std::move(v));
    }
    for (const PathMatch& m : st.paths) {
        std::vector<int> v{-3};
        for (const HalfLink& e : m.s_path) v.push_back(e.link);
        v.push_back(-4);
        for (const HalfLink& e : m.t_path) v.push_back(e.link);
        parts.push_back(std::move(v));
    }
    std::sort(parts.begin(), parts.end());
    std::vector<int> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

Correspondence Search::run() {
    std::vector<State> dfs;
    // Start pairs (4.2): junction pairs below t_in, cheapest first.
    const bool junctions = !gs_.junctions.empty() && !gt_.junctions.empty();
    const std::vector<int>& ks = junctions ? gs_.junctions : gs_.key_nodes;
    const std::vector<int>& kt = junctions ? gt_.junctions : gt_.key_nodes;
    std::vector<std::pair<double, std::pair<int, int>>> starts;
    for (int a : ks)
        for (int b : kt) starts.push_back({node_cost(gs_, {a}, gt_, {b}, o_.epsilon), {a, b}});
    std::sort(starts.begin(), starts.end());
    size_t count = 0;
    while (count < starts.size() && count < static_cast<size_t>(std::max(1, o_.max_start_pairs)) &&
           starts[count].first < o_.t_in)
        ++count;
    if (count == 0 && !starts.empty()) {
        count = 1;
        report_.warn("correspond_no_start_below_t_in",
                     "no junction pair costs less than t_in; the cheapest (" +
                         std::to_string(starts[0].first) + ") starts the search");
    }
    std::set<std::pair<std::vector<int>, std::vector<int>>> seen;
    const std::vector<char> none_s(gs_.node_count(), 0), none_t(gt_.node_count(), 0);
    std::vector<State> start_states;
    for (size_t i = 0; i < count; ++i) {
        if (i > 0 && !budget_left()) break;  // the first start pair is always explored
        const auto [a, b] = starts[i].second;
        std::vector<int> cs = cluster_around(gs_, a, td_s_, o_.t_r, none_s);
        std::vector<int> ct = cluster_around(gt_, b, td_t_, o_.t_r, none_t);
        double c = node_cost(gs_, cs, gt_, ct, o_.epsilon);
        if (!(c < o_.t_n) || (cs.size() == 1 && ct.size() == 1)) {
            cs = {a};
            ct = {b};
            c = starts[i].first;
        }
        std::vector<int> ss = cs, tt = ct;
        std::sort(ss.begin(), ss.end());
        std::sort(tt.begin(), tt.end());
        if (!seen.insert({ss, tt}).second) continue;
        State st = empty_state();
        const int id = accept_pair(st, cs, ct, c, true, false);
        max_node_ = std::max(max_node_, c);
        Pending p;
        p.s = cs;
        p.t = ct;
        p.pair = id;
        st.stack.push_back(std::move(p));
        ++tree_nodes_;
        start_states.push_back(std::move(st));
    }
    const int start_count = static_cast<int>(start_states.size());
    for (auto it = start_states.rbegin(); it != start_states.rend(); ++it) dfs.push_back(std::move(*it));

    while (!dfs.empty()) {
        progress_.check();
        State st = std::move(dfs.back());
        dfs.pop_back();
        if (st.stack.empty()) {
            leaves_.push_back(std::move(st));
            continue;
        }
        // Far beyond the bound: abandon unfinished branches once one candidate exists.
        if (!leaves_.empty() && elapsed() > 3.0 * o_.max_seconds) {
            stopped_ = true;
            continue;
        }
        expand(std::move(st), dfs);
    }

    Correspondence best;
    if (leaves_.empty()) {
        best = result(empty_state());
    } else {
        std::set<std::vector<int>> unique;
        double best_cost = std::numeric_limits<double>::infinity();
        int best_leaf = 0;
        for (size_t i = 0; i < leaves_.size(); ++i) {
            if (!unique.insert(signature(leaves_[i])).second) continue;
            // eq. 4.7, in logarithms: the product of many small factors underflows.
            double cost = 0.0;
            for (double cn : leaves_[i].node_costs)
                cost += std::log10(std::max(o_.cost_floor, max_node_ > 0.0 ? cn / max_node_ : 1.0));
            for (double cl : leaves_[i].link_costs)
                cost += std::log10(std::max(o_.cost_floor, max_link_ > 0.0 ? cl / max_link_ : 1.0));
            if (std::getenv("ST_CORR_DEBUG")) {
                std::fprintf(stderr, "leaf %zu: log10 %.3f nodes", i, cost);
                for (double cn : leaves_[i].node_costs) std::fprintf(stderr, " %.5f", cn);
                std::fprintf(stderr, " links");
                for (double cl : leaves_[i].link_costs) std::fprintf(stderr, " %.5f", cl);
                std::fprintf(stderr, "\n");
            }
            if (cost < best_cost) best_cost = cost, best_leaf = static_cast<int>(i);
        }
        best = result(leaves_[best_leaf]);
        best.log10_leaf_cost = best_cost;
        best.unique_leaves = static_cast<int>(unique.size());
    }
    best.leaves = static_cast<int>(leaves_.size());
    best.tree_nodes_explored = tree_nodes_;
    best.start_pairs = start_count;
    best.stopped_early = stopped_;
    best.max_node_cost = max_node_;
    best.max_link_cost = max_link_;
    return best;
}

}  // namespace

namespace correspond_detail {

Correspondence match_graphs(const SkeletonGraph& gs, const SkeletonGraph& gt,
                            const CorrespondOptions& options, const Progress& progress,
                            Report& report) {
    const Skeleton& source = *gs.s;
    const Skeleton& target = *gt.s;
    if (!(options.max_length_ratio == 0.0 || options.max_length_ratio >= 1.0))
        throw InputError("correspond.max_length_ratio must be 0 (off) or >= 1");
    if (!(options.spur_length >= 0.0)) throw InputError("correspond.spur_length must be >= 0");
    if (!(options.cluster_violation >= 0.0)) throw InputError("correspond.cluster_violation must be >= 0");
    if (!(options.radius_along_links >= 0.0)) throw InputError("correspond.radius_along_links must be >= 0");
    StageTimer timer(report, "correspond");
    const auto t0 = Clock::now();
    Correspondence c;
    if (source.links.empty() || target.links.empty()) {
        report.warn("correspond_empty_skeleton",
                    std::string("the ") + (source.links.empty() ? "source" : "target") +
                        " skeleton has no links; nothing is matched");
        c.source_node_match.assign(source.node_count(), -1);
        c.target_node_match.assign(target.node_count(), -1);
        c.source_link_match.assign(source.links.size(), {});
        c.target_link_match.assign(target.links.size(), {});
        for (int n = 0; n < source.node_count(); ++n) c.unmatched_source_nodes.push_back(n);
        for (int n = 0; n < target.node_count(); ++n) c.unmatched_target_nodes.push_back(n);
        for (size_t l = 0; l < source.links.size(); ++l) c.unmatched_source_links.push_back(static_cast<int>(l));
        for (size_t l = 0; l < target.links.size(); ++l) c.unmatched_target_links.push_back(static_cast<int>(l));
    } else {
        Search search(gs, gt, options, progress, report);
        c = search.run();
    }
    c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    report.set_counter("correspond.tree_nodes", c.tree_nodes_explored);
    report.set_counter("correspond.leaves", c.leaves);
    report.set_counter("correspond.node_pairs", static_cast<double>(c.node_pairs.size()));
    report.set_counter("correspond.link_pairs", static_cast<double>(c.link_pairs.size()));
    return c;
}

}  // namespace correspond_detail

Correspondence match_skeletons(const Skeleton& source, const SurfaceFunctions& fs,
                               const Skeleton& target, const SurfaceFunctions& ft,
                               const CorrespondOptions& options, const Progress& progress,
                               Report& report) {
    const auto t0 = Clock::now();
    SkeletonGraph gs, gt;
    {
        StageTimer timer(report, "correspond");
        gs = build_graph(source, fs);
        gt = build_graph(target, ft);
    }
    Correspondence c = correspond_detail::match_graphs(gs, gt, options, progress, report);
    c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();  // the graphs too
    return c;
}

}  // namespace segtransfer
