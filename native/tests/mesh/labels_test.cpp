#include "fixtures/broken_meshes.h"
#include "mesh/test_files.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

using namespace segtransfer;
namespace fx = segtransfer::fixtures;
using segtransfer::testing_files::contains;
using segtransfer::testing_files::intake;
using segtransfer::testing_files::TempDir;

namespace {

template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(LabelMapping, TriangleLabelsFollowTheirPolygon) {
    const Mesh mesh = intake(fx::cube_quads());
    const std::vector<int> polygon = {0, 1, 2, 3, -1, 5};
    const std::vector<int> triangle = triangle_labels_from_polygons(mesh, polygon);
    ASSERT_EQ(triangle.size(), 12u);
    for (int t = 0; t < 12; ++t) EXPECT_EQ(triangle[t], polygon[mesh.triangle_polygon[t]]);
    EXPECT_EQ(polygon_labels_from_triangles(mesh, triangle), polygon);
}

TEST(LabelMapping, PolygonLabelIsTheAreaMajority) {
    // Polygon 0 has one big triangle (area 2) and two small ones (0.5 each): the big one's
    // label wins although the small ones are more. Polygon 1 is its own single triangle.
    Mesh mesh;
    mesh.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(1, 0, 1), Vec3(0, 1, 1),
                      Vec3(5, 5, 5)};
    mesh.triangles = {{0, 1, 2}, {0, 3, 4}, {0, 4, 3}, {0, 1, 5}};
    mesh.triangle_polygon = {0, 0, 0, 1};
    mesh.polygon_count = 3;  // polygon 2 has no triangles (a dropped zero-area face)
    ASSERT_NEAR(triangle_area(mesh, 0), 2.0, 1e-12);
    ASSERT_LT(triangle_area(mesh, 1) + triangle_area(mesh, 2), 2.0);
    EXPECT_EQ(polygon_labels_from_triangles(mesh, {9, 7, 7, 4}), (std::vector<int>{9, 4, -1}));
    // Triangles listed out of polygon order give the same answer.
    mesh.triangles = {{0, 1, 5}, {0, 3, 4}, {0, 1, 2}, {0, 4, 3}};
    mesh.triangle_polygon = {1, 0, 0, 0};
    EXPECT_EQ(polygon_labels_from_triangles(mesh, {4, 7, 9, 7}), (std::vector<int>{9, 4, -1}));
}

TEST(LabelMapping, AreaTieGoesToTheSmallerLabel) {
    PolygonSoup soup;
    soup.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    soup.indices = {0, 1, 2, 3};
    soup.sizes = {4};
    const Mesh mesh = intake(soup);
    ASSERT_EQ(mesh.triangle_count(), 2);
    EXPECT_EQ(polygon_labels_from_triangles(mesh, {5, 2}), std::vector<int>{2});
    EXPECT_EQ(polygon_labels_from_triangles(mesh, {2, 5}), std::vector<int>{2});
    EXPECT_EQ(polygon_labels_from_triangles(mesh, {3, -1}), std::vector<int>{-1});
}

TEST(LabelMapping, WrongLengthsAreInputErrors) {
    const Mesh mesh = intake(fx::cube_quads());
    EXPECT_TRUE(contains(error_of([&] { triangle_labels_from_polygons(mesh, {1, 2}); }),
                         "2 entries but the mesh has 6 faces"));
    EXPECT_TRUE(contains(error_of([&] { polygon_labels_from_triangles(mesh, {1}); }),
                         "1 entries but the mesh has 12 triangles"));
}

TEST(LabelMapping, LabelledVerticesAreTheCornersOfLabelledTriangles) {
    const Mesh mesh = intake(fx::cube_quads());
    std::vector<int> labels(mesh.triangle_count(), kUnassigned);
    labels[0] = 3;
    const std::vector<char> v = labelled_vertices(mesh, labels);
    ASSERT_EQ(static_cast<int>(v.size()), mesh.vertex_count());
    for (int i = 0; i < mesh.vertex_count(); ++i) {
        const auto& f = mesh.triangles[0];
        const bool corner = i == f[0] || i == f[1] || i == f[2];
        EXPECT_EQ(v[i] != 0, corner) << "vertex " << i;
    }
    EXPECT_EQ(std::count(v.begin(), v.end(), 1), 3);
    const std::vector<char> none = labelled_vertices(mesh, std::vector<int>(mesh.triangle_count(), kUnassigned));
    EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(LabelValidation, NamesTheFirstBadFace) {
    const Mesh mesh = intake(fx::cube_quads());
    Labels labels;
    labels.ids = {0, 1, 0, 1, 0, -1};
    labels.names = {"a", "b"};
    EXPECT_NO_THROW(validate_labels(mesh, labels));
    labels.ids[3] = 2;
    EXPECT_EQ(error_of([&] { validate_labels(mesh, labels); }),
              "face 3 has label 2 but only 2 part names are given");
    labels.ids[3] = -4;
    EXPECT_TRUE(contains(error_of([&] { validate_labels(mesh, labels); }), "face 3 has label -4"));
    labels.ids.pop_back();
    EXPECT_EQ(error_of([&] { validate_labels(mesh, labels); }),
              "labels have 5 entries but the mesh has 6 faces");
    labels.names.clear();
    labels.ids = {0, 1, 7, 1, 0, -1};
    EXPECT_NO_THROW(validate_labels(mesh, labels));  // unnamed: any value >= -1
}

TEST(LabelFiles, SegRoundTrip) {
    TempDir dir;
    const std::vector<int> ids = {0, 3, 3, -1, 2};
    write_seg(dir.file("a.seg"), ids);
    const Labels labels = read_labels_file(dir.file("a.seg"), 5);
    EXPECT_EQ(labels.ids, ids);
    EXPECT_FALSE(labels.has_names());
}

TEST(LabelFiles, LabelsTxtRoundTripKeepsNamesAndUnlabelledFaces) {
    TempDir dir;
    Labels labels;
    labels.names = {"head", "torso", "tail"};
    labels.ids = {1, 0, -1, 1, 0, 0};
    write_labels_txt(dir.file("x_labels.txt"), labels);
    const Labels back = read_labels_file(dir.file("x_labels.txt"), 6);
    // "tail" has no face so it is not written; the others keep their faces by name.
    ASSERT_EQ(back.ids.size(), 6u);
    EXPECT_EQ(back.ids[2], kUnassigned);
    for (int f = 0; f < 6; ++f)
        if (labels.ids[f] >= 0) {
            EXPECT_EQ(back.names[back.ids[f]], labels.names[labels.ids[f]]);
        }
}

TEST(LabelFiles, LabelsTxtMergesRepeatedNamesAndReadsCrlf) {
    TempDir dir;
    const std::string path = dir.write("m_labels.txt", "leg\r\n1 2 \r\nhead\r\n3\r\nleg\r\n5\r\n");
    const Labels labels = read_labels_txt(path, 5);
    EXPECT_EQ(labels.names, (std::vector<std::string>{"leg", "head"}));
    EXPECT_EQ(labels.ids, (std::vector<int>{0, 0, 1, -1, 0}));
}

TEST(LabelFiles, LabelsTxtErrorsNameFileAndLine) {
    TempDir dir;
    const std::string range = dir.write("r_labels.txt", "a\n1 2\nb\n3 2001\n");
    EXPECT_EQ(error_of([&] { read_labels_txt(range, 2000); }),
              range + " line 4: face 2001 out of range (mesh has 2000 faces, numbered from 1)");
    const std::string twice = dir.write("t_labels.txt", "a\n1 2\nb\n3 2\n");
    const std::string message = error_of([&] { read_labels_txt(twice, 10); });
    EXPECT_TRUE(contains(message, twice + " line 4: face 2 is listed twice")) << message;
    EXPECT_TRUE(contains(message, "'a'")) << message;
    const std::string word = dir.write("w_labels.txt", "a\n1 x2\n");
    EXPECT_TRUE(contains(error_of([&] { read_labels_txt(word, 10); }),
                         word + " line 2: face number 'x2' is not an integer"));
    const std::string zero = dir.write("z_labels.txt", "a\n0\n");
    EXPECT_TRUE(contains(error_of([&] { read_labels_txt(zero, 10); }), "face 0 out of range"));
}

// corpus labels_txt_truncated: a file ending right after a part name was read as an empty
// last part, so a truncated file passed silently (docs/reliability.md).
TEST(LabelFiles, LabelsTxtEndingAfterAPartNameIsTruncated) {
    TempDir dir;
    const std::string cut = dir.write("c_labels.txt", "head\n1 2\ntail\n");
    EXPECT_EQ(error_of([&] { read_labels_txt(cut, 4); }),
              cut + " line 3: the file ends after part name 'tail' without its line of face "
                    "numbers (truncated? an empty part needs an empty line after its name)");
    const std::string no_newline = dir.write("n_labels.txt", "head\n1 2\ntail");
    EXPECT_TRUE(contains(error_of([&] { read_labels_txt(no_newline, 4); }), "line 3: the file ends"));
    // an empty part written out in full (its faces line is blank) is still fine
    const Labels empty = read_labels_txt(dir.write("e_labels.txt", "head\n1 2\ntail\n\n"), 4);
    EXPECT_EQ(empty.names, (std::vector<std::string>{"head", "tail"}));
    EXPECT_EQ(empty.ids, (std::vector<int>{0, 0, -1, -1}));
}

TEST(LabelFiles, SegErrorsNameFileAndLine) {
    TempDir dir;
    const std::string short_file = dir.write("s.seg", "1\n2\n");
    EXPECT_EQ(error_of([&] { read_seg(short_file, 3); }),
              short_file + ": has 2 lines but the mesh has 3 faces (one line per face)");
    const std::string long_file = dir.write("l.seg", "1\n2\n3\n4\n");
    EXPECT_TRUE(contains(error_of([&] { read_seg(long_file, 3); }), "more lines than the mesh has faces"));
    const std::string word = dir.write("w.seg", "1\n2.5\n3\n");
    EXPECT_EQ(error_of([&] { read_seg(word, 3); }), word + " line 2: segment '2.5' is not an integer");
    const std::string gap = dir.write("g.seg", "1\n\n3\n");
    EXPECT_TRUE(contains(error_of([&] { read_seg(gap, 2); }), gap + " line 2: blank line"));
    EXPECT_NO_THROW(read_seg(dir.write("t.seg", "1\n2\n\n"), 2));  // trailing blank lines are fine
    EXPECT_TRUE(contains(error_of([&] { read_labels_file(dir.write("b.seg", std::string("1\n\0\n", 4)), 2); }),
                         "not a text"));
}

TEST(LabelFiles, MissingAndUnknownFilesAreIoErrors) {
    TempDir dir;
    EXPECT_THROW(read_labels_file(dir.file("none.seg"), 3), IoError);
    EXPECT_TRUE(contains(error_of([&] { read_labels_file(dir.file("none.seg"), 3); }), "none.seg: cannot open"));
    EXPECT_THROW(read_labels_file(dir.write("x.csv", "1\n"), 1), IoError);
}

TEST(LabelFiles, BenchmarkLabelsAndSegsRead) {
    const std::string psb = segtransfer::testing_files::psb_dir();
    if (psb.empty()) GTEST_SKIP() << "benchmark not unpacked in " SEGTRANSFER_SOURCE_DIR "/build/psb";
    namespace fs = std::filesystem;
    int files = 0;
    for (const auto& category : fs::directory_iterator(fs::path(psb) / "labels")) {
        for (const auto& entry : fs::directory_iterator(category.path())) {
            const std::string name = entry.path().filename().string();
            const std::string id = name.substr(0, name.find('_'));
            const PolygonSoup soup = read_mesh_file(psb + "/off/" + id + ".off");
            const int faces = static_cast<int>(soup.sizes.size());
            const Labels labels = read_labels_file(entry.path().string(), faces);
            EXPECT_EQ(static_cast<int>(labels.ids.size()), faces) << name;
            EXPECT_GE(labels.names.size(), 1u) << name;
            const fs::path seg = fs::path(psb) / "seg" / id / (id + "_0.seg");
            if (fs::exists(seg)) {
                EXPECT_EQ(static_cast<int>(read_labels_file(seg.string(), faces).ids.size()), faces);
            }
            ++files;
        }
    }
    EXPECT_GT(files, 0);
}
