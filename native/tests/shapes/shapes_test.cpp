// Tests of the generated shapes: what every later stage relies on (one closed oriented piece,
// the right parts, in the right places, the same every time).

#include "fixtures/shapes.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/io.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fx = segtransfer::fixtures;
using segtransfer::Mesh;
using segtransfer::Vec3;

namespace {

// Counted independently of the generator's own check.
struct EdgeCounts {
    int edges = 0;               // undirected
    int bad_edges = 0;           // used other than exactly twice in opposite directions
    int components = 0;          // by shared edges
    int euler = 0;               // V - E + F
    int degenerate = 0;          // triangles with a repeated vertex or zero area
};

EdgeCounts count_edges(const Mesh& mesh) {
    EdgeCounts c;
    std::map<std::pair<int, int>, std::pair<int, int>> uses;  // (min, max) -> (a->b, b->a)
    std::map<std::pair<int, int>, std::vector<int>> faces_of;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const auto& f = mesh.triangles[t];
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
            segtransfer::triangle_area(mesh, t) <= 0)
            ++c.degenerate;
        for (int k = 0; k < 3; ++k) {
            const int a = f[k], b = f[(k + 1) % 3];
            auto& u = uses[{std::min(a, b), std::max(a, b)}];
            (a < b ? u.first : u.second)++;
            faces_of[{std::min(a, b), std::max(a, b)}].push_back(t);
        }
    }
    c.edges = static_cast<int>(uses.size());
    for (const auto& [e, u] : uses)
        if (u.first != 1 || u.second != 1) ++c.bad_edges;
    std::vector<int> parent(mesh.triangle_count());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const auto& [e, ts] : faces_of)
        for (int t : ts) parent[find(t)] = find(ts[0]);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        if (find(t) == t) ++c.components;
    c.euler = mesh.vertex_count() - c.edges + mesh.triangle_count();
    return c;
}

double signed_volume(const Mesh& mesh) {
    double v = 0;
    for (const auto& f : mesh.triangles)
        v += mesh.positions[f[0]].dot(mesh.positions[f[1]].cross(mesh.positions[f[2]]));
    return v / 6.0;
}

// Generalised winding number: ~1 inside a closed outward surface, ~0 outside.
double winding_number(const Mesh& mesh, const Vec3& p) {
    double total = 0;
    for (const auto& f : mesh.triangles) {
        const Vec3 a = mesh.positions[f[0]] - p, b = mesh.positions[f[1]] - p,
                   c = mesh.positions[f[2]] - p;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        const double num = a.dot(b.cross(c));
        const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        total += 2.0 * std::atan2(num, den);
    }
    return total / (4.0 * M_PI);
}

// Area of each label value (per polygon labels, polygon areas from the triangulation).
std::vector<double> label_areas(const fx::Shape& s, const Mesh& mesh) {
    std::vector<double> areas(s.labels.names.size(), 0.0);
    const std::vector<double> poly = segtransfer::polygon_areas(mesh);
    for (size_t f = 0; f < poly.size(); ++f) areas[s.labels.ids[f]] += poly[f];
    return areas;
}

// Number of edge-connected pieces of the faces of fine part `part`.
int part_pieces(const fx::Shape& s, const Mesh& mesh, int part) {
    std::map<std::pair<int, int>, std::vector<int>> faces_of;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        if (s.face_part[mesh.triangle_polygon[t]] != part) continue;
        const auto& f = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            const int a = f[k], b = f[(k + 1) % 3];
            faces_of[{std::min(a, b), std::max(a, b)}].push_back(t);
        }
    }
    std::map<int, int> parent;
    std::function<int(int)> find = [&](int x) {
        auto it = parent.find(x);
        if (it == parent.end()) return parent[x] = x;
        return it->second == x ? x : parent[x] = find(it->second);
    };
    for (const auto& [e, ts] : faces_of)
        for (int t : ts) parent[find(t)] = find(ts[0]);
    std::set<int> roots;
    for (const auto& [t, p] : parent) roots.insert(find(t));
    return static_cast<int>(roots.size());
}

fx::ShapeParams params_of(fx::Body body, int faces) {
    fx::ShapeParams p;
    p.body = body;
    p.target_faces = faces;
    return p;
}

fx::ShapeParams varied(fx::Body body, uint32_t seed, int faces) {
    fx::ShapeParams p = params_of(body, faces);
    p.seed = seed;
    p.pose = 1.0;
    p.proportion = 1.0;
    p.noise = 0.3;
    return p;
}

void expect_closed_sphere(const fx::Shape& s, const std::string& what) {
    const Mesh mesh = fx::to_mesh(s);
    const EdgeCounts c = count_edges(mesh);
    EXPECT_EQ(c.bad_edges, 0) << what << ": edges not used exactly twice, in opposite directions";
    EXPECT_EQ(c.components, 1) << what;
    EXPECT_EQ(c.euler, 2) << what << ": genus " << (2 - c.euler) / 2;
    EXPECT_EQ(c.degenerate, 0) << what;
    EXPECT_GT(signed_volume(mesh), 0.0) << what << ": faces point inwards";
}

const std::vector<std::string> kBipedCoarse = {"torso", "neck",     "head",     "ear",
                                               "tail",  "upperarm", "lowerarm", "hand",
                                               "upperleg", "lowerleg", "foot"};
const std::vector<std::string> kQuadrupedCoarse = {"torso", "neck",     "head",     "ear",
                                                   "tail",  "upperleg", "lowerleg", "foot"};

}  // namespace

// --- topology and resolution ------------------------------------------------------------------

class ShapeResolution : public ::testing::TestWithParam<std::tuple<fx::Body, int>> {};

TEST_P(ShapeResolution, IsOneClosedOrientedSphereNearTheFaceTarget) {
    const auto [body, faces] = GetParam();
    const auto start = std::chrono::steady_clock::now();
    const fx::Shape s = fx::make_shape(params_of(body, faces));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RecordProperty("seconds", std::to_string(seconds));
    std::printf("%s %d faces: %zu faces in %.3f s\n", fx::body_name(body), faces,
                s.soup.sizes.size(), seconds);
    expect_closed_sphere(s, fx::body_name(body));
    const double n = static_cast<double>(s.soup.sizes.size());
    EXPECT_NEAR(n / faces, 1.0, 0.3);
    EXPECT_TRUE(
        std::all_of(s.soup.sizes.begin(), s.soup.sizes.end(), [](int k) { return k == 3; }));
}

INSTANTIATE_TEST_SUITE_P(Sizes, ShapeResolution,
                         ::testing::Combine(::testing::Values(fx::Body::Biped, fx::Body::Quadruped),
                                            ::testing::Values(2000, 20000, 200000)),
                         [](const auto& test) {
                             return std::string(fx::body_name(std::get<0>(test.param))) + "_" +
                                    std::to_string(std::get<1>(test.param));
                         });

// Every variation at once, many seeds, coarse and medium: still one closed sphere, all parts.
class ShapeVariation : public ::testing::TestWithParam<std::tuple<fx::Body, uint32_t, int>> {};

TEST_P(ShapeVariation, StaysOneClosedSphereWithEveryPart) {
    const auto [body, seed, faces] = GetParam();
    fx::ShapeParams p = varied(body, seed, faces);
    p.asymmetric = seed % 2 == 1;
    p.noise = 0.1 * (seed % 6);  // 0 .. 0.5
    p.fine_names = true;
    const fx::Shape s = fx::make_shape(p);
    expect_closed_sphere(s, "seed " + std::to_string(seed));
    EXPECT_NEAR(static_cast<double>(s.soup.sizes.size()) / faces, 1.0, 0.3);
    const std::vector<double> areas = label_areas(s, fx::to_mesh(s));
    for (size_t v = 0; v < areas.size(); ++v) EXPECT_GT(areas[v], 0.0) << s.labels.names[v];
}

INSTANTIATE_TEST_SUITE_P(Seeds, ShapeVariation,
                         ::testing::Combine(::testing::Values(fx::Body::Biped, fx::Body::Quadruped),
                                            ::testing::Range(1u, 9u),
                                            ::testing::Values(2000, 8000)));

TEST(Shapes, QuadsModeKeepsQuadsAndTriangulatesClosed) {
    fx::ShapeParams p = params_of(fx::Body::Quadruped, 10000);
    p.quads = true;
    const fx::Shape s = fx::make_shape(p);
    const size_t quads = std::count(s.soup.sizes.begin(), s.soup.sizes.end(), 4);
    EXPECT_EQ(quads, s.soup.sizes.size());
    EXPECT_NEAR(static_cast<double>(s.soup.sizes.size()) / 10000, 1.0, 0.3);
    const Mesh mesh = fx::to_mesh(s);
    EXPECT_EQ(mesh.triangle_count(), 2 * static_cast<int>(quads));
    EXPECT_EQ(mesh.polygon_count, static_cast<int>(s.soup.sizes.size()));
    EXPECT_FALSE(mesh.stats.is_triangle_input);
    expect_closed_sphere(s, "quads");
    EXPECT_EQ(s.labels.ids.size(), s.soup.sizes.size());
}

TEST(Shapes, ToMeshMapsTrianglesToPolygons) {
    const fx::Shape s = fx::make_shape(params_of(fx::Body::Biped, 2000));
    const Mesh mesh = fx::to_mesh(s);
    ASSERT_EQ(mesh.triangle_count(), static_cast<int>(s.soup.sizes.size()));
    for (int t = 0; t < mesh.triangle_count(); ++t) ASSERT_EQ(mesh.triangle_polygon[t], t);
    EXPECT_EQ(mesh.vertex_count(), static_cast<int>(s.soup.positions.size()));
    EXPECT_TRUE(mesh.stats.closed);
    EXPECT_EQ(mesh.stats.components, 1);
}

// --- parts and labels -------------------------------------------------------------------------

TEST(Shapes, CoarsePartSetsMatchTheBenchmarkNames) {
    for (const auto& [body, names] : {std::pair{fx::Body::Biped, kBipedCoarse},
                                      std::pair{fx::Body::Quadruped, kQuadrupedCoarse}}) {
        const fx::Shape s = fx::make_shape(params_of(body, 5000));
        EXPECT_EQ(s.labels.names, names) << fx::body_name(body);
        EXPECT_EQ(fx::expected_part_names(params_of(body, 5000)), names);
    }
}

TEST(Shapes, FinePartSetsNameEachSide) {
    fx::ShapeParams p = params_of(fx::Body::Biped, 5000);
    p.fine_names = true;
    const std::vector<std::string> biped = {
        "torso",          "neck",         "head",         "ear_left",        "ear_right",
        "tail",           "arm_upper_left", "arm_lower_left", "hand_left",   "arm_upper_right",
        "arm_lower_right", "hand_right",  "leg_upper_left", "leg_lower_left", "foot_left",
        "leg_upper_right", "leg_lower_right", "foot_right"};
    EXPECT_EQ(fx::make_shape(p).labels.names, biped);

    p.body = fx::Body::Quadruped;
    const fx::Shape q = fx::make_shape(p);
    ASSERT_EQ(q.labels.names.size(), 18u);  // 6 centre parts + 4 legs x 3
    for (const char* name : {"leg_upper_front_left", "leg_lower_front_right", "foot_back_left",
                             "leg_upper_back_right", "ear_left", "tail"})
        EXPECT_NE(std::find(q.labels.names.begin(), q.labels.names.end(), name),
                  q.labels.names.end())
            << name;
}

TEST(Shapes, MissingTailAndEarsAreAbsentParts) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        fx::ShapeParams p = params_of(body, 5000);
        p.tail = false;
        const fx::Shape no_tail = fx::make_shape(p);
        EXPECT_EQ(no_tail.find_part("tail"), -1);
        EXPECT_EQ(std::count(no_tail.labels.names.begin(), no_tail.labels.names.end(), "tail"), 0);
        expect_closed_sphere(no_tail, "no tail");
        p.ears = false;
        const fx::Shape bare = fx::make_shape(p);
        EXPECT_EQ(std::count(bare.labels.names.begin(), bare.labels.names.end(), "ear"), 0);
        EXPECT_EQ(bare.labels.names.size() + 2,
                  (body == fx::Body::Biped ? kBipedCoarse : kQuadrupedCoarse).size());
        for (const fx::Extremity& e : bare.extremities)
            EXPECT_NE(bare.parts[e.part].coarse_name, "tail");
    }
}

TEST(Shapes, EveryFaceLabelledAndEveryPartHasArea) {
    for (bool fine : {false, true}) {
        fx::ShapeParams p = varied(fx::Body::Biped, 4, 20000);
        p.fine_names = fine;
        const fx::Shape s = fx::make_shape(p);
        ASSERT_EQ(s.labels.ids.size(), s.soup.sizes.size());
        ASSERT_EQ(s.face_part.size(), s.soup.sizes.size());
        for (size_t f = 0; f < s.labels.ids.size(); ++f) {
            ASSERT_GE(s.labels.ids[f], 0) << "face " << f;
            ASSERT_LT(s.labels.ids[f], static_cast<int>(s.labels.names.size()));
            ASSERT_EQ(s.labels.ids[f], s.parts[s.face_part[f]].label) << "face " << f;
        }
        const std::vector<double> areas = label_areas(s, fx::to_mesh(s));
        const double total = std::accumulate(areas.begin(), areas.end(), 0.0);
        for (size_t v = 0; v < areas.size(); ++v)
            EXPECT_GT(areas[v], 0.001 * total) << s.labels.names[v];
    }
}

TEST(Shapes, CoarseNamesShareOneLabelAcrossSides) {
    const fx::Shape s = fx::make_shape(params_of(fx::Body::Quadruped, 5000));
    for (const fx::Part& part : s.parts) {
        EXPECT_EQ(s.labels.names[part.label], part.coarse_name) << part.name;
        if (part.mirror >= 0) {
            EXPECT_EQ(s.parts[part.mirror].label, part.label) << part.name;
        }
    }
}

TEST(Shapes, MirrorsAndSidesAreConsistent) {
    const fx::Shape s = fx::make_shape(params_of(fx::Body::Biped, 5000));
    for (size_t i = 0; i < s.parts.size(); ++i) {
        const fx::Part& p = s.parts[i];
        if (p.side == fx::Side::Center) {
            EXPECT_EQ(p.mirror, -1) << p.name;
            continue;
        }
        ASSERT_GE(p.mirror, 0) << p.name;
        EXPECT_EQ(s.parts[p.mirror].mirror, static_cast<int>(i));
        EXPECT_NE(s.parts[p.mirror].side, p.side);
        EXPECT_EQ(s.parts[p.mirror].coarse_name, p.coarse_name);
        EXPECT_GT(p.radius, 0.0);
    }
}

// +y is the creature's left: faces of left parts lie at y > 0.
TEST(Shapes, LeftPartsAreOnPositiveY) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        fx::ShapeParams p = params_of(body, 8000);
        p.fine_names = true;
        const fx::Shape s = fx::make_shape(p);
        const Mesh mesh = fx::to_mesh(s);
        std::vector<double> y(s.parts.size(), 0.0);
        std::vector<int> n(s.parts.size(), 0);
        for (int t = 0; t < mesh.triangle_count(); ++t) {
            y[s.face_part[t]] += segtransfer::triangle_centroid(mesh, t).y();
            ++n[s.face_part[t]];
        }
        for (size_t i = 0; i < s.parts.size(); ++i) {
            if (s.parts[i].side == fx::Side::Center) continue;
            const double mean = y[i] / n[i];
            EXPECT_EQ(mean > 0, s.parts[i].side == fx::Side::Left)
                << s.parts[i].name << " " << mean;
        }
    }
}

// Each fine part is one connected patch of the surface: labels are spatially coherent.
TEST(Shapes, EachFinePartIsOneConnectedPatch) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        for (uint32_t seed : {0u, 5u}) {
            fx::ShapeParams p = seed == 0 ? params_of(body, 20000) : varied(body, seed, 20000);
            p.fine_names = true;
            const fx::Shape s = fx::make_shape(p);
            const Mesh mesh = fx::to_mesh(s);
            for (size_t i = 0; i < s.parts.size(); ++i)
                EXPECT_EQ(part_pieces(s, mesh, static_cast<int>(i)), 1)
                    << fx::body_name(body) << " seed " << seed << " " << s.parts[i].name;
        }
    }
}

// --- figure: extremities, junctions, pose ---------------------------------------------------

TEST(Shapes, ExtremitiesLieOnTheSurfaceOfTheirPart) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        for (double noise : {0.0, 0.3}) {
            fx::ShapeParams p = varied(body, 2, 20000);
            p.noise = noise;
            const fx::Shape s = fx::make_shape(p);
            const Mesh mesh = fx::to_mesh(s);
            // head, 2 ears, tail, and 4 hands/feet
            EXPECT_EQ(s.extremities.size(), 8u);
            for (const fx::Extremity& e : s.extremities) {
                const std::string& name = s.parts[e.part].name;
                // Within the noise and the voxel of the analytic tip.
                const double tolerance =
                    2.0 * s.voxel_size + noise * std::min(s.parts[e.part].radius, 0.1) + 1e-9;
                EXPECT_LT((e.position - e.tip).norm(), tolerance) << name;
                EXPECT_EQ(e.position, s.soup.positions[e.vertex]);
                // The faces around the tip vertex belong to that part.
                int around = 0, own = 0;
                std::string others;
                for (int t = 0; t < mesh.triangle_count(); ++t) {
                    const auto& f = mesh.triangles[t];
                    if (f[0] != e.vertex && f[1] != e.vertex && f[2] != e.vertex) continue;
                    ++around;
                    own += s.face_part[t] == e.part;
                    if (s.face_part[t] != e.part) others += " " + s.parts[s.face_part[t]].name;
                }
                EXPECT_GT(around, 0) << name;
                EXPECT_EQ(own, around) << fx::body_name(body) << " noise " << noise << " " << name
                                       << " has faces of" << others;
            }
        }
    }
}

TEST(Shapes, JunctionsAreInsideWhereAPartMeetsItsParent) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        const fx::Shape s = fx::make_shape(varied(body, 3, 8000));
        const Mesh mesh = fx::to_mesh(s);
        std::set<int> attached;
        for (const fx::Junction& j : s.junctions) {
            const fx::Part& part = s.parts[j.part];
            EXPECT_EQ(j.parent, part.parent) << part.name;
            EXPECT_EQ(j.position, s.joints[j.joint].position);
            EXPECT_GT(winding_number(mesh, j.position), 0.5) << part.name << " junction outside";
            attached.insert(j.part);
        }
        // Every part but the torso is attached exactly once.
        EXPECT_EQ(attached.size(), s.parts.size() - 1);
        EXPECT_EQ(s.junctions.size(), s.parts.size() - 1);
        int to_torso = 0;
        for (const fx::Junction& j : s.junctions) to_torso += j.parent == s.find_part("torso");
        EXPECT_EQ(to_torso, 6);  // neck, tail and four limbs
    }
}

TEST(Shapes, BonesJoinJointsOfTheirPart) {
    const fx::Shape s = fx::make_shape(params_of(fx::Body::Quadruped, 5000));
    std::vector<int> bones_per_part(s.parts.size(), 0);
    for (const fx::Bone& b : s.bones) {
        ASSERT_GE(b.from, 0);
        ASSERT_LT(b.to, static_cast<int>(s.joints.size()));
        EXPECT_GT((s.joints[b.to].position - s.joints[b.from].position).norm(), 0.05);
        EXPECT_GT(b.radius_from, 0.0);
        ++bones_per_part[b.part];
    }
    for (size_t i = 0; i < s.parts.size(); ++i)
        EXPECT_GE(bones_per_part[i], 1) << s.parts[i].name;
    EXPECT_EQ(bones_per_part[s.find_part("tail")], 3);
}

TEST(Shapes, PoseMovesTheLimbsButKeepsTheParts) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        fx::ShapeParams rest = params_of(body, 8000);
        fx::ShapeParams posed = rest;
        posed.pose = 1.0;
        const fx::Shape a = fx::make_shape(rest);
        const fx::Shape b = fx::make_shape(posed);
        EXPECT_EQ(a.labels.names, b.labels.names);
        ASSERT_EQ(a.joints.size(), b.joints.size());
        double moved = 0;
        for (size_t j = 0; j < a.joints.size(); ++j) {
            EXPECT_EQ(a.joints[j].name, b.joints[j].name);
            moved = std::max(moved, (a.joints[j].position - b.joints[j].position).norm());
        }
        EXPECT_GT(moved, 0.3) << fx::body_name(body);
        // The torso does not move.
        const int torso = a.find_part("torso");
        for (const fx::Bone& bone : a.bones)
            if (bone.part == torso) {
                EXPECT_EQ(a.joints[bone.from].position, b.joints[bone.from].position);
            }
    }
}

TEST(Shapes, FullPoseBendsElbowsAndKneesNinetyDegrees) {
    fx::ShapeParams p = params_of(fx::Body::Biped, 2000);
    p.pose = 1.0;
    p.seed = 11;
    const fx::Shape s = fx::make_shape(p);
    auto joint = [&](const std::string& name) {
        for (const fx::Joint& j : s.joints)
            if (j.name == name) return j.position;
        ADD_FAILURE() << "no joint " << name;
        return Vec3(0, 0, 0);
    };
    for (const char* side : {"_left", "_right"}) {
        for (auto [top, mid, low] : {std::array<std::string, 3>{"shoulder", "elbow", "wrist"},
                                     std::array<std::string, 3>{"hip", "knee", "ankle"}}) {
            const Vec3 u = (joint(mid + side) - joint(top + side)).normalized();
            const Vec3 v = (joint(low + side) - joint(mid + side)).normalized();
            const double bend = std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180 / M_PI;
            EXPECT_GE(bend, 0.8 * 90 - 3) << mid << side;  // legs spread 10 degrees sideways
            EXPECT_LE(bend, 90 + 1) << mid << side;
        }
    }
}

TEST(Shapes, ProportionChangesLimbLengthsWithinFortyPercent) {
    fx::ShapeParams p = params_of(fx::Body::Biped, 2000);
    const fx::Shape rest = fx::make_shape(p);
    p.proportion = 1.0;
    auto length = [](const fx::Shape& s, const std::string& a, const std::string& b) {
        Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();
        for (const fx::Joint& j : s.joints) {
            if (j.name == a) pa = j.position;
            if (j.name == b) pb = j.position;
        }
        return (pb - pa).norm();
    };
    bool changed = false;
    for (uint32_t seed = 1; seed <= 6; ++seed) {
        p.seed = seed;
        const fx::Shape s = fx::make_shape(p);
        using Pair = std::pair<std::string, std::string>;
        const std::array<Pair, 3> bones = {Pair{"shoulder_left", "elbow_left"},
                                           Pair{"hip_right", "knee_right"},
                                           Pair{"neck_base", "neck_top"}};
        for (const auto& [a, b] : bones) {
            const double ratio = length(s, a, b) / length(rest, a, b);
            EXPECT_GE(ratio, 0.6 - 1e-9) << a;
            EXPECT_LE(ratio, 1.4 + 1e-9) << a;
            changed |= std::abs(ratio - 1.0) > 0.05;
        }
        // Symmetric unless asked: both arms the same length.
        EXPECT_NEAR(length(s, "shoulder_left", "elbow_left"),
                    length(s, "shoulder_right", "elbow_right"), 1e-12);
    }
    EXPECT_TRUE(changed);
}

TEST(Shapes, AsymmetricVariantTellsLeftFromRight) {
    for (fx::Body body : {fx::Body::Biped, fx::Body::Quadruped}) {
        fx::ShapeParams p = params_of(body, 8000);
        p.asymmetric = true;
        p.fine_names = true;
        const fx::Shape s = fx::make_shape(p);
        expect_closed_sphere(s, "asymmetric");
        const std::string left = body == fx::Body::Biped ? "hand_left" : "foot_front_left";
        const std::string right = body == fx::Body::Biped ? "hand_right" : "foot_front_right";
        const std::string top_l = body == fx::Body::Biped ? "shoulder_left" : "shoulder_front_left";
        const std::string top_r =
            body == fx::Body::Biped ? "shoulder_right" : "shoulder_front_right";
        Vec3 tip_l = Vec3::Zero(), tip_r = Vec3::Zero(), sl = Vec3::Zero(), sr = Vec3::Zero(),
             tail_tip = Vec3::Zero();
        for (const fx::Extremity& e : s.extremities) {
            if (s.parts[e.part].name == left) tip_l = e.position;
            if (s.parts[e.part].name == right) tip_r = e.position;
            if (s.parts[e.part].name == "tail") tail_tip = e.position;
        }
        for (const fx::Joint& j : s.joints) {
            if (j.name == top_l) sl = j.position;
            if (j.name == top_r) sr = j.position;
        }
        EXPECT_GT((tip_l - sl).norm(), 1.15 * (tip_r - sr).norm()) << fx::body_name(body);
        EXPECT_GT(tail_tip.y(), 0.15) << "tail turned to the left";
        // And the plain one is symmetric.
        p.asymmetric = false;
        const fx::Shape sym = fx::make_shape(p);
        for (const fx::Extremity& e : sym.extremities)
            if (sym.parts[e.part].name == "tail") {
                EXPECT_NEAR(e.tip.y(), 0.0, 1e-12);
            }
    }
}

TEST(Shapes, NoiseMovesTheSurfaceButNotTheParts) {
    fx::ShapeParams p = params_of(fx::Body::Quadruped, 8000);
    const fx::Shape smooth = fx::make_shape(p);
    p.noise = 0.5;
    const fx::Shape bumpy = fx::make_shape(p);
    EXPECT_EQ(smooth.labels.names, bumpy.labels.names);
    EXPECT_NE(smooth.soup.positions, bumpy.soup.positions);
    expect_closed_sphere(bumpy, "noise 0.5");
    p.seed = 1;
    const fx::Shape other = fx::make_shape(p);
    EXPECT_NE(bumpy.soup.positions, other.soup.positions) << "the seed drives the noise";
}

// --- determinism and errors -----------------------------------------------------------------

TEST(Shapes, SameParamsGiveBitIdenticalOutput) {
    fx::ShapeParams p = varied(fx::Body::Biped, 7, 20000);
    p.asymmetric = true;
    const fx::Shape a = fx::make_shape(p);
    const fx::Shape b = fx::make_shape(p);
    ASSERT_EQ(a.soup.positions.size(), b.soup.positions.size());
    for (size_t v = 0; v < a.soup.positions.size(); ++v)
        for (int k = 0; k < 3; ++k)
            ASSERT_EQ(std::memcmp(&a.soup.positions[v][k], &b.soup.positions[v][k],
                                  sizeof(double)),
                      0)
                << "vertex " << v;
    EXPECT_EQ(a.soup.indices, b.soup.indices);
    EXPECT_EQ(a.soup.sizes, b.soup.sizes);
    EXPECT_EQ(a.labels.ids, b.labels.ids);
    EXPECT_EQ(a.labels.names, b.labels.names);
    EXPECT_EQ(a.voxel_size, b.voxel_size);
}

TEST(Shapes, SeedAloneChangesNothingWithoutVariation) {
    fx::ShapeParams p = params_of(fx::Body::Biped, 2000);
    const fx::Shape a = fx::make_shape(p);
    p.seed = 99;
    const fx::Shape b = fx::make_shape(p);
    EXPECT_EQ(a.soup.positions, b.soup.positions);
}

TEST(Shapes, OutOfRangeParametersAreInputErrors) {
    auto with = [](auto edit) {
        fx::ShapeParams p;
        edit(p);
        return p;
    };
    EXPECT_THROW(fx::make_shape(with([](auto& p) { p.pose = 1.5; })), segtransfer::InputError);
    EXPECT_THROW(fx::make_shape(with([](auto& p) { p.proportion = -0.1; })),
                 segtransfer::InputError);
    EXPECT_THROW(fx::make_shape(with([](auto& p) { p.noise = 0.8; })), segtransfer::InputError);
    EXPECT_THROW(fx::make_shape(with([](auto& p) { p.target_faces = 10; })),
                 segtransfer::InputError);
    EXPECT_THROW(fx::parse_body("octopus"), segtransfer::InputError);
    EXPECT_EQ(fx::parse_body("quadruped"), fx::Body::Quadruped);
}

// --- the program ------------------------------------------------------------------------------

TEST(ShapesProgram, WritesOffLabelsAndSeg) {
    const std::string program = std::string(SEGTRANSFER_BINARY_DIR) + "/bin/segtransfer_shapes";
    if (!std::ifstream(program)) GTEST_SKIP() << program << " not built";
    const std::string stem = ::testing::TempDir() + "shapes_program_test";
    const std::string cmd = program +
                            " --body quadruped --seed 3 --pose 0.5 --faces 3000 --fine-names "
                            "--no-tail --out " + stem + ".off > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

    fx::ShapeParams p;
    p.body = fx::Body::Quadruped;
    p.seed = 3;
    p.pose = 0.5;
    p.target_faces = 3000;
    p.fine_names = true;
    p.tail = false;
    const fx::Shape s = fx::make_shape(p);

    // Read back with the io module.
    const segtransfer::PolygonSoup soup = segtransfer::read_mesh_file(stem + ".off");
    EXPECT_EQ(soup.sizes, s.soup.sizes);
    EXPECT_EQ(soup.indices, s.soup.indices);
    ASSERT_EQ(soup.positions.size(), s.soup.positions.size());
    for (size_t v = 0; v < soup.positions.size(); ++v)
        ASSERT_LT((soup.positions[v] - s.soup.positions[v]).norm(), 1e-6) << "vertex " << v;
    const int nf = static_cast<int>(soup.sizes.size());
    EXPECT_EQ(segtransfer::read_seg(stem + ".seg", nf).ids, s.labels.ids);
    const segtransfer::Labels txt = segtransfer::read_labels_txt(stem + "_labels.txt", nf);
    ASSERT_EQ(txt.names.size(), s.labels.names.size());
    for (int f = 0; f < nf; ++f)
        ASSERT_EQ(txt.names[txt.ids[f]], s.labels.names[s.labels.ids[f]]) << "face " << f;
    for (const char* ext : {".off", ".seg", "_labels.txt"}) std::remove((stem + ext).c_str());
}
