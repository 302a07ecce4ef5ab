// Tests of the rigid-alignment + nearest-surface-point baseline (align/nearest.h).
// Test meshes are built here (boxes, an icosphere, an "L" of boxes with a label per box) so the
// tests do not depend on the shape generator.

#include "segtransfer/align/nearest.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>

namespace segtransfer {
namespace {

struct LabelledMesh {
    Mesh mesh;
    std::vector<int> labels;  // per triangle
};

void finish(Mesh& m) {
    m.triangle_polygon.resize(m.triangles.size());
    for (int t = 0; t < m.triangle_count(); ++t) m.triangle_polygon[t] = t;
    m.polygon_count = m.triangle_count();
}

void append(LabelledMesh& to, const Mesh& part, int label) {
    const int offset = to.mesh.vertex_count();
    to.mesh.positions.insert(to.mesh.positions.end(), part.positions.begin(), part.positions.end());
    for (const auto& f : part.triangles)
        to.mesh.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    to.labels.insert(to.labels.end(), part.triangles.size(), label);
    finish(to.mesh);
}

// Closed axis-aligned box, each face an n x n grid of quads split in two (faces do not share
// vertices; this test code needs no manifold connectivity).
Mesh box(const Vec3& lo, const Vec3& hi, int n) {
    Mesh m;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const int base = m.vertex_count();
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3 p;
                    p[axis] = side ? hi[axis] : lo[axis];
                    p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
                    p[v] = lo[v] + (hi[v] - lo[v]) * j / n;
                    m.positions.push_back(p);
                }
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const int a = base + i * (n + 1) + j, b = a + n + 1, c = b + 1, d = a + 1;
                    if (side) {
                        m.triangles.push_back({a, b, c});
                        m.triangles.push_back({a, c, d});
                    } else {
                        m.triangles.push_back({a, c, b});
                        m.triangles.push_back({a, d, c});
                    }
                }
        }
    }
    finish(m);
    return m;
}

// An "L" of two boxes plus a post on one arm's end: no proper rotation maps it onto itself and
// it is chiral (its mirror image is no rotation of it). Small gaps keep the parts' faces apart.
LabelledMesh l_shape(int n = 4) {
    LabelledMesh l;
    append(l, box({0.0, 0.0, 0.0}, {3.0, 0.6, 0.5}, n), 0);
    append(l, box({0.0, 0.65, 0.0}, {0.6, 2.0, 0.5}, n), 1);
    append(l, box({2.4, 0.0, 0.55}, {3.0, 0.6, 1.3}, n), 2);
    return l;
}

Mesh icosphere(int level) {
    Mesh m;
    const double g = (1.0 + std::sqrt(5.0)) / 2.0;
    m.positions = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                   {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                   {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
            return mid[key] = m.vertex_count() - 1;
        };
        std::vector<std::array<int, 3>> next;
        for (const auto& f : m.triangles) {
            const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
            next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
        }
        m.triangles = std::move(next);
    }
    for (Vec3& p : m.positions) p.normalize();
    finish(m);
    return m;
}

// Midpoint subdivision: every triangle becomes four (a re-triangulation of the same surface).
LabelledMesh subdivide(const LabelledMesh& in) {
    LabelledMesh out;
    out.mesh.positions = in.mesh.positions;
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        out.mesh.positions.push_back(0.5 * (in.mesh.positions[a] + in.mesh.positions[b]));
        return mid[key] = out.mesh.vertex_count() - 1;
    };
    for (int t = 0; t < in.mesh.triangle_count(); ++t) {
        const auto& f = in.mesh.triangles[t];
        const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
        out.mesh.triangles.insert(out.mesh.triangles.end(),
                                  {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
        out.labels.insert(out.labels.end(), 4, in.labels[t]);
    }
    finish(out.mesh);
    return out;
}

Mesh transformed(const Mesh& in, double scale, const Eigen::Matrix3d& rotation, const Vec3& shift) {
    Mesh out = in;
    for (Vec3& p : out.positions) p = scale * rotation * p + shift;
    return out;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

double area_accuracy(const Mesh& mesh, const std::vector<int>& truth, const std::vector<int>& got) {
    double hit = 0.0, total = 0.0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        if (truth[t] < 0) continue;
        const double a = triangle_area(mesh, t);
        total += a;
        if (got[t] == truth[t]) hit += a;
    }
    return total > 0 ? hit / total : 0.0;
}

TEST(AxisRotations, AreTheTwentyFourProperSignedPermutations) {
    const auto& r = axis_rotations();
    EXPECT_TRUE(r[0].isIdentity());
    for (int i = 0; i < 24; ++i) {
        EXPECT_NEAR(r[i].determinant(), 1.0, 1e-12);
        EXPECT_TRUE((r[i] * r[i].transpose()).isIdentity(1e-12));
        for (int j = 0; j < i; ++j) EXPECT_FALSE(r[i].isApprox(r[j])) << i << " == " << j;
    }
}

TEST(ClosestPointOnTriangle, MatchesDenseSearchOnRandomTriangles) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto random_vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 a = random_vec(), b = random_vec();
        // Every fifth triangle degenerate (collinear or a repeated vertex).
        const Vec3 c = trial % 10 == 0 ? a : trial % 5 == 0 ? Vec3(0.3 * a + 0.7 * b) : random_vec();
        const Vec3 p = 2.0 * random_vec();
        const Vec3 q = closest_point_on_triangle(p, a, b, c);
        double best = std::numeric_limits<double>::infinity();
        const int n = 300;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const Vec3 x = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
                best = std::min(best, (x - p).norm());
            }
        EXPECT_LE((q - p).norm(), best + 1e-12) << "trial " << trial;
        EXPECT_NEAR((q - p).norm(), best, 0.01) << "trial " << trial;
    }
}

TEST(NearestSource, ClosestLabelledTriangleMatchesBruteForce) {
    LabelledMesh l = l_shape(3);
    for (std::size_t t = 0; t < l.labels.size(); t += 3) l.labels[t] = kUnassigned;
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 4.0);
    for (int i = 0; i < 500; ++i) {
        const Vec3 p(u(rng), u(rng), u(rng) * 0.6);
        double best = std::numeric_limits<double>::infinity();
        for (int t = 0; t < l.mesh.triangle_count(); ++t) {
            if (l.labels[t] < 0) continue;
            const auto& f = l.mesh.triangles[t];
            best = std::min(best, (closest_point_on_triangle(p, l.mesh.positions[f[0]],
                                                             l.mesh.positions[f[1]],
                                                             l.mesh.positions[f[2]]) - p).norm());
        }
        Vec3 q;
        const int t = source.closest_labelled_triangle(p, &q);
        ASSERT_GE(t, 0);
        EXPECT_GE(l.labels[t], 0) << "an unlabelled triangle was returned";
        EXPECT_NEAR((q - p).norm(), best, 1e-9) << "query " << i;
    }
}

TEST(NearestSource, TransferOfFarPointsMatchesBruteForce) {
    // Target far from and unlike the source: transfer bounds each query by the previous
    // answer, which must never change the label.
    LabelledMesh l = l_shape(3);
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    const Mesh target = icosphere(2);
    RigidAlignment far;
    far.scale = 3.0;
    far.translation = Vec3(1.0, 5.0, -2.0);
    Report report;
    const auto got = source.transfer(target, far, Progress{}, report);
    for (int t = 0; t < target.triangle_count(); ++t) {
        const Vec3 p = 3.0 * triangle_centroid(target, t) + far.translation;
        double best = std::numeric_limits<double>::infinity();
        int label = -1;
        for (int s = 0; s < l.mesh.triangle_count(); ++s) {
            const auto& f = l.mesh.triangles[s];
            const double d = (closest_point_on_triangle(p, l.mesh.positions[f[0]],
                                                        l.mesh.positions[f[1]],
                                                        l.mesh.positions[f[2]]) - p).norm();
            if (d < best - 1e-12) {
                best = d;
                label = l.labels[s];
            }
        }
        EXPECT_EQ(got[t], label) << "target triangle " << t;
    }
}

TEST(NearestSource, AlignRecoversRotationScaleAndTranslation) {
    const LabelledMesh l = l_shape();
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-5.0, 5.0), s(0.3, 4.0);
    for (int trial = 0; trial < 6; ++trial) {
        const Eigen::Matrix3d q = random_rotation(rng);
        const double scale = s(rng);
        const Vec3 shift(u(rng), u(rng), u(rng));
        const Mesh target = transformed(l.mesh, scale, q, shift);
        Report report;
        const RigidAlignment a = source.align(target, Progress{}, report);
        // target = scale q source + shift, so source = q^T (target - shift) / scale.
        EXPECT_TRUE(a.rotation.isApprox(q.transpose(), 1e-6)) << "trial " << trial;
        EXPECT_NEAR(a.scale, 1.0 / scale, 1e-9);
        EXPECT_TRUE(a.translation.isApprox(-q.transpose() * shift / scale, 1e-6));
        EXPECT_LT(a.chamfer, 1e-6);
        EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-9);
    }
}

TEST(NearestSource, TransferOntoItselfKeepsEveryLabel) {
    const LabelledMesh l = l_shape();
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(l.mesh, Progress{}, report);
    EXPECT_EQ(source.transfer(l.mesh, a, Progress{}, report), l.labels);
    EXPECT_FALSE(report.has("icp_iteration_limit"));
}

TEST(NearestSource, TransferOntoSubdividedMovedCopyIsAccurate) {
    const LabelledMesh l = l_shape();
    const LabelledMesh fine = subdivide(subdivide(l));
    std::mt19937 rng(5);
    const Mesh target = transformed(fine.mesh, 0.2, random_rotation(rng), Vec3(10, -3, 2));
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(target, Progress{}, report);
    const auto labels = source.transfer(target, a, Progress{}, report);
    EXPECT_GE(area_accuracy(target, fine.labels, labels), 0.99);
}

TEST(NearestSource, ReflectedCopyIsNotMatchedByAReflection) {
    const LabelledMesh l = l_shape();
    Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
    mirror(0, 0) = -1.0;
    Mesh reflected = transformed(l.mesh, 1.0, mirror, Vec3(1, 2, 3));
    for (auto& f : reflected.triangles) std::swap(f[1], f[2]);
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(reflected, Progress{}, report);
    EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-9);
    EXPECT_GT(a.chamfer, 0.01) << "a chiral shape matched its mirror image exactly";
}

TEST(NearestSource, UnlabelledSourceFacesTakeTheNearestLabelledPart) {
    LabelledMesh l = l_shape();
    std::vector<int> labels = l.labels;
    for (int& v : labels)
        if (v == 1) v = kUnassigned;
    NearestSource source(l.mesh, labels, AlignOptions{});
    Report report;
    const auto got = source.transfer(l.mesh, source.align(l.mesh, Progress{}, report), Progress{},
                                     report);
    for (int t = 0; t < l.mesh.triangle_count(); ++t) {
        if (l.labels[t] == 1) EXPECT_EQ(got[t], 0) << "the arm next to box 0 should take its label";
        else EXPECT_EQ(got[t], l.labels[t]);
    }
}

TEST(NearestSource, RefusesSourceWithoutLabelledFaces) {
    const LabelledMesh l = l_shape(1);
    const std::vector<int> none(l.labels.size(), kUnassigned);
    try {
        NearestSource source(l.mesh, none, AlignOptions{});
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("source has no labelled faces"), std::string::npos);
    }
}

TEST(NearestSource, RefusesDegenerateMeshes) {
    Mesh point;
    point.positions = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    point.triangles = {{0, 1, 2}};
    finish(point);
    EXPECT_THROW(NearestSource(point, {0}, AlignOptions{}), InputError);

    Mesh collinear;
    collinear.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    collinear.triangles = {{0, 1, 2}, {2, 1, 0}};
    finish(collinear);
    const LabelledMesh l = l_shape(1);
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    Report report;
    EXPECT_THROW(source.align(collinear, Progress{}, report), InputError);
    EXPECT_THROW(source.align(Mesh{}, Progress{}, report), InputError);

    EXPECT_THROW(NearestSource(l.mesh, {0, 1}, AlignOptions{}), InputError);  // label count
    Mesh broken = l.mesh;
    broken.triangles[4][1] = 100000;
    EXPECT_THROW(source.align(broken, Progress{}, report), InputError);
}

TEST(NearestSource, AmbiguousAxesStillAlign) {
    // A sphere (all PCA axes ambiguous) and a flat square (one zero variance).
    std::mt19937 rng(2);
    const Mesh sphere = icosphere(3);
    std::vector<int> labels(sphere.triangles.size());
    for (int t = 0; t < sphere.triangle_count(); ++t)
        labels[t] = triangle_centroid(sphere, t).z() > 0 ? 1 : 0;
    NearestSource source(sphere, labels, AlignOptions{});
    Report report;
    const RigidAlignment a =
        source.align(transformed(sphere, 2.0, random_rotation(rng), Vec3(1, 1, 1)), Progress{}, report);
    EXPECT_NEAR(a.scale, 0.5, 1e-9);
    EXPECT_LT(a.chamfer, 0.05);

    Mesh flat = box({0, 0, 0}, {2, 1, 0}, 6);
    std::vector<int> flat_labels(flat.triangles.size(), 0);
    NearestSource flat_source(flat, flat_labels, AlignOptions{});
    const RigidAlignment b =
        flat_source.align(transformed(flat, 1.0, random_rotation(rng), Vec3::Zero()), Progress{}, report);
    EXPECT_LT(b.chamfer, 1e-3);
}

TEST(NearestSource, WarnsWhenIcpHitsItsIterationBound) {
    const LabelledMesh l = l_shape();
    AlignOptions options;
    options.icp_iterations = 1;
    options.icp_tolerance = 0.0;
    NearestSource source(l.mesh, l.labels, options);
    std::mt19937 rng(1);
    Report report;
    source.align(transformed(l.mesh, 1.0, random_rotation(rng), Vec3::Zero()), Progress{}, report);
    EXPECT_TRUE(report.has("icp_iteration_limit"));
}

TEST(NearestSource, ReportsTimesAndAlignmentData) {
    const LabelledMesh l = l_shape();
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(l.mesh, Progress{}, report);
    source.transfer(l.mesh, a, Progress{}, report);
    EXPECT_GT(report.seconds().count("align"), 0u);
    EXPECT_GT(report.seconds().count("nearest"), 0u);
    ASSERT_TRUE(report.data().contains("align"));
    EXPECT_EQ(report.data()["align"]["rotation_index"].get<int>(), a.rotation_index);
    EXPECT_DOUBLE_EQ(report.data()["align"]["chamfer"].get<double>(), a.chamfer);
    EXPECT_DOUBLE_EQ(report.data()["align"]["scale"].get<double>(), a.scale);
}

TEST(NearestSource, CancelledProgressStopsAlignAndTransfer) {
    const LabelledMesh l = l_shape();
    NearestSource source(l.mesh, l.labels, AlignOptions{});
    auto token = std::make_shared<CancelToken>();
    token->cancel();
    const Progress cancelled(nullptr, token);
    Report report;
    EXPECT_THROW(source.align(l.mesh, cancelled, report), CancelledError);
    EXPECT_THROW(source.transfer(l.mesh, RigidAlignment{}, cancelled, report), CancelledError);
}

TEST(NearestSource, IsDeterministic) {
    const LabelledMesh l = l_shape();
    std::mt19937 rng(9);
    const Mesh target = transformed(subdivide(l).mesh, 1.5, random_rotation(rng), Vec3(0, 1, 0));
    Report r1, r2;
    NearestSource s1(l.mesh, l.labels, AlignOptions{}), s2(l.mesh, l.labels, AlignOptions{});
    const RigidAlignment a1 = s1.align(target, Progress{}, r1), a2 = s2.align(target, Progress{}, r2);
    EXPECT_EQ(a1.rotation, a2.rotation);
    EXPECT_EQ(a1.chamfer, a2.chamfer);
    EXPECT_EQ(s1.transfer(target, a1, Progress{}, r1), s2.transfer(target, a2, Progress{}, r2));
}

// --- benchmark data (skipped when absent) ---------------------------------------------------

Mesh read_off(const std::string& path) {
    std::ifstream in(path);
    std::string magic;
    int nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    Mesh m;
    m.positions.resize(nv);
    for (auto& p : m.positions) in >> p.x() >> p.y() >> p.z();
    m.triangles.resize(nf);
    for (auto& f : m.triangles) {
        int k = 0;
        in >> k >> f[0] >> f[1] >> f[2];
    }
    if (!in) throw IoError("cannot read " + path);
    finish(m);
    return m;
}

// _labels.txt: a part name line, then a line of 1-based face indices; names share `ids`.
std::vector<int> read_labels(const std::string& path, int faces, std::map<std::string, int>& ids) {
    std::ifstream in(path);
    std::vector<int> labels(faces, kUnassigned);
    std::string name, line;
    while (std::getline(in, name)) {
        if (name.empty() || !std::getline(in, line)) continue;
        const int id = ids.emplace(name, static_cast<int>(ids.size())).first->second;
        std::istringstream faces_in(line);
        for (int f; faces_in >> f;) labels.at(f - 1) = id;
    }
    return labels;
}

TEST(NearestSourcePsb, HumanOneOntoHumanTwo) {
    const std::string root = std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb";
    if (!std::filesystem::exists(root + "/off/1.off"))
        GTEST_SKIP() << "benchmark data not unpacked in " << root << " (see psb/README.md)";
    std::map<std::string, int> ids;
    const Mesh human1 = read_off(root + "/off/1.off"), human2 = read_off(root + "/off/2.off");
    const auto labels1 = read_labels(root + "/labels/Human/1_labels.txt", human1.triangle_count(), ids);
    const auto labels2 = read_labels(root + "/labels/Human/2_labels.txt", human2.triangle_count(), ids);
    NearestSource source(human1, labels1, AlignOptions{});
    Report report;
    const RigidAlignment a = source.align(human2, Progress{}, report);
    const double accuracy = area_accuracy(human2, labels2, source.transfer(human2, a, Progress{}, report));
    RecordProperty("accuracy", std::to_string(accuracy));
    std::cout << "Human 1 -> 2: accuracy " << accuracy << ", rotation " << a.rotation_index
              << ", chamfer " << a.chamfer << ", align " << report.seconds("align")
              << " s, nearest " << report.seconds("nearest") << " s\n";
    EXPECT_GT(accuracy, 0.5);
}

}  // namespace
}  // namespace segtransfer
