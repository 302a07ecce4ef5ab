#include "fixtures/broken_meshes.h"
#include "mesh/test_files.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <string>

using namespace segtransfer;
namespace fx = segtransfer::fixtures;
using segtransfer::testing_files::contains;
using segtransfer::testing_files::TempDir;

namespace {

std::string read_error(const std::string& path) {
    try {
        read_mesh_file(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

void expect_same_soup(const PolygonSoup& a, const PolygonSoup& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (std::size_t v = 0; v < a.positions.size(); ++v)
        EXPECT_EQ(a.positions[v], b.positions[v]) << "vertex " << v;  // exact: shortest round trip
    EXPECT_EQ(a.sizes, b.sizes);
    EXPECT_EQ(a.indices, b.indices);
}

// A soup with a triangle, a quad and a non-convex hexagon, with awkward coordinates.
PolygonSoup mixed_soup() {
    PolygonSoup s;
    s.positions = {Vec3(0.1, 1.0 / 3.0, -2e-7), Vec3(1, 0, 0),       Vec3(1, 1, 0),
                   Vec3(0, 1, 0),               Vec3(2.5, 0.25, 1e10), Vec3(-3, 0.5, 0),
                   Vec3(0.5, 0.5, 0.5)};
    s.indices = {0, 1, 2, 0, 2, 3, 6, 1, 4, 5, 3, 2, 6};
    s.sizes = {3, 4, 6};
    return s;
}

// Binary PLY writer of the test, in either byte order.
class Bytes {
public:
    explicit Bytes(bool big) : big_(big) {}
    template <class T>
    Bytes& put(T v) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof v);
        if (big_) std::reverse(b, b + sizeof v);
        data_.append(reinterpret_cast<const char*>(b), sizeof v);
        return *this;
    }
    const std::string& str() const { return data_; }

private:
    bool big_;
    std::string data_;
};

std::string binary_ply(bool big, int faces_written) {
    // Vertex with float x y z plus a uchar colour and a double extra; faces with a uchar count,
    // int indices and an extra list of floats (skipped); plus an unrelated element at the end.
    std::string header = std::string("ply\nformat ") +
                         (big ? "binary_big_endian" : "binary_little_endian") +
                         " 1.0\ncomment made by a test\nelement vertex 4\nproperty float x\n"
                         "property float y\nproperty float z\nproperty uchar red\n"
                         "property double quality\nelement face 2\n"
                         "property list uchar int vertex_indices\nproperty list uchar float texcoord\n"
                         "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    Bytes b(big);
    const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
    for (const auto& v : p) b.put(v[0]).put(v[1]).put(v[2]).put<std::uint8_t>(200).put(0.25);
    if (faces_written > 0) {
        b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
        b.put<std::uint8_t>(2).put(0.5f).put(0.5f);
    }
    if (faces_written > 1) {
        b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(2).put<std::int32_t>(3);
        b.put<std::uint8_t>(0);
        b.put<std::int32_t>(0).put<std::int32_t>(1);
    }
    return header + b.str();
}

}  // namespace

TEST(MeshFiles, RoundTripOffObjPly) {
    TempDir dir;
    const PolygonSoup soup = mixed_soup();
    for (const char* name : {"m.off", "m.obj", "m.ply", "UPPER.OFF"}) {
        write_mesh_file(dir.file(name), soup);
        SCOPED_TRACE(name);
        expect_same_soup(read_mesh_file(dir.file(name)), soup);
    }
}

TEST(MeshFiles, RoundTripKeepsLargePolygons) {
    TempDir dir;
    const PolygonSoup star = fx::nonconvex_ngon(300);  // > 255 corners: PLY needs an int count
    for (const char* name : {"s.off", "s.obj", "s.ply"}) {
        write_mesh_file(dir.file(name), star);
        SCOPED_TRACE(name);
        expect_same_soup(read_mesh_file(dir.file(name)), star);
    }
}

TEST(MeshFiles, WriteLeavesNoTemporaryFiles) {
    TempDir dir;
    write_mesh_file(dir.file("a.off"), fx::tetrahedron());
    write_mesh_file(dir.file("a.off"), fx::cube_quads());  // replaces
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.file(""))) count += !e.is_directory();
    EXPECT_EQ(count, 1);
    EXPECT_EQ(read_mesh_file(dir.file("a.off")).sizes.size(), 6u);
    EXPECT_THROW(write_mesh_file(dir.file("no_such_folder/a.off"), fx::tetrahedron()), IoError);
    EXPECT_THROW(write_mesh_file(dir.file("a.stl"), fx::tetrahedron()), IoError);
}

TEST(OffFiles, BenchmarkHeaderCommentsAndOneLineCounts) {
    TempDir dir;
    const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const PolygonSoup a = read_mesh_file(dir.write("a.off", "OFF\n4 4 6\n" + body));
    EXPECT_EQ(a.positions.size(), 4u);
    EXPECT_EQ(a.sizes, (std::vector<int>{3, 3, 3, 3}));
    expect_same_soup(read_mesh_file(dir.write("b.off", "OFF 4 4 6\r\n" + body)), a);
    expect_same_soup(
        read_mesh_file(dir.write("c.off", "# made by hand\nOFF\n\n# counts\n4 4 0 # edges\n" + body)),
        a);
    expect_same_soup(read_mesh_file(dir.write("d.off", "4 4 6\n" + body)), a);  // no keyword
    const PolygonSoup coff = read_mesh_file(dir.write(
        "f.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 7\n"));
    EXPECT_EQ(coff.positions[1], Vec3(1, 0, 0));
    EXPECT_EQ(coff.indices, (std::vector<int>{0, 1, 2}));
    const PolygonSoup noff =
        read_mesh_file(dir.write("g.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
    EXPECT_EQ(noff.positions[2], Vec3(0, 1, 0));
}

TEST(OffFiles, ErrorsNameFileAndLine) {
    TempDir dir;
    const std::string two = dir.write("mesh.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(read_error(two), two + " line 4: expected 3 coordinates, got 2");
    const std::string word = dir.write("w.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(read_error(word), word + " line 4: coordinate 'zero' is not a number");
    const std::string range = dir.write("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
    EXPECT_EQ(read_error(range),
              range + " line 6: face 0 has vertex index 9 out of range (file has 3 vertices)");
    const std::string few = dir.write("f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
    EXPECT_EQ(read_error(few), few + " line 6: face 0 lists 4 corners but the line has 3 indices");
    const std::string two_corners = dir.write("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    EXPECT_TRUE(contains(read_error(two_corners), "line 6: face 0 has 2 corners (needs at least 3)"));
    const std::string header = dir.write("h.off", "OFX\n3 1 0\n");
    EXPECT_TRUE(contains(read_error(header), header + " line 1: expected the OFF header"));
    EXPECT_TRUE(contains(read_error(dir.write("4.off", "4OFF\n1 0 0\n0 0 0 0\n")), "unsupported OFF variant"));
    EXPECT_TRUE(contains(read_error(dir.write("e.off", "")), "empty file"));
    EXPECT_TRUE(contains(read_error(dir.write("n.off", "OFF\n3 -1 0\n")), "line 2: expected vertex and face counts"));
}

TEST(OffFiles, TruncatedFilesSayHowFarTheyGot) {
    TempDir dir;
    std::string text = "OFF\n12 2 0\n";
    for (int i = 0; i < 10; ++i) text += "0 0 " + std::to_string(i) + ".5\n";
    text += "0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n";  // padding so the counts fit the size
    std::string cut = text.substr(0, text.find("0 0 0\n0 0 0\n"));
    cut += "# end of what was written\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n";
    const std::string path = dir.write("mesh.off", cut);
    EXPECT_EQ(read_error(path), path + ": file ends after 10 of 12 vertices");
    std::string whole = "OFF\n12 1 0\n";
    for (int i = 0; i < 12; ++i) whole += "0.125 0.25 " + std::to_string(i) + "\n";
    whole += "3 0 1 2\n";
    const std::string cut_path = dir.write("cut.off", whole.substr(0, whole.find("0.125 0.25 10")));
    EXPECT_EQ(read_error(cut_path), cut_path + ": file ends after 10 of 12 vertices");
    std::string faces = "OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n";
    faces += std::string(40, ' ');
    const std::string path2 = dir.write("faces.off", faces);
    EXPECT_EQ(read_error(path2), path2 + ": file ends after 2 of 5 faces");
}

TEST(OffFiles, GarbageCountsNeverAllocate) {
    TempDir dir;
    const std::string path = dir.write("huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
    const std::string message = read_error(path);
    EXPECT_TRUE(contains(message, path + " line 2: header says 2000000000 vertices")) << message;
    const std::string lying = dir.write("lying.off", "OFF\n100000000 100000000 0\n0 0 0\n");
    EXPECT_EQ(read_error(lying), lying + ": file ends after 1 of 100000000 vertices");
    EXPECT_TRUE(contains(read_error(dir.write("big.off", "OFF\n99999999999999999999 1 0\n")), "line 2"));
}

TEST(ObjFiles, SlashFormsNegativeIndicesAndOtherRecords) {
    TempDir dir;
    const std::string text =
        "# comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
        "vt 0 0\nvn 0 0 1\ng group\nusemtl red\ns off\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\n"
        "f 1/1 3/1 4/1\nl 1 2\n";
    const PolygonSoup soup = read_mesh_file(dir.write("a.obj", text));
    EXPECT_EQ(soup.positions.size(), 4u);
    EXPECT_EQ(soup.sizes, (std::vector<int>{3, 3, 3}));
    EXPECT_EQ(soup.indices, (std::vector<int>{0, 1, 2, 0, 2, 3, 0, 2, 3}));
    // A face may name a vertex defined further down.
    const PolygonSoup forward = read_mesh_file(dir.write("b.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
    EXPECT_EQ(forward.indices, (std::vector<int>{0, 1, 2}));
}

TEST(ObjFiles, ErrorsNameFileAndLine) {
    TempDir dir;
    const std::string zero = dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    EXPECT_EQ(read_error(zero), zero + " line 4: vertex index 0 is invalid (OBJ indices start at 1)");
    const std::string back = dir.write("b.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
    EXPECT_TRUE(contains(read_error(back), back + " line 3: relative vertex index -3"));
    const std::string range = dir.write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 30\n");
    EXPECT_EQ(read_error(range), range + " line 5: vertex index 30 out of range (file has 3 vertices)");
    const std::string coords = dir.write("c.obj", "v 0 0\n");
    EXPECT_EQ(read_error(coords), coords + " line 1: expected 3 coordinates, got 2");
    const std::string corner = dir.write("k.obj", "v 0 0 0\nf a/1 2 3\n");
    EXPECT_TRUE(contains(read_error(corner), corner + " line 2: face corner 'a/1'"));
    const std::string text = dir.write("t.obj", "hello world\nthis is a letter\n");
    EXPECT_TRUE(contains(read_error(text), text + " line 1: unrecognised record 'hello'"));
}

TEST(ObjFiles, BinaryGarbageIsAClearError) {
    TempDir dir;
    std::string garbage;
    unsigned state = 12345;
    for (int i = 0; i < 5000; ++i) {
        state = state * 1103515245u + 12345u;
        garbage += static_cast<char>(state >> 24);
    }
    const std::string path = dir.write("garbage.obj", garbage);
    const std::string message = read_error(path);
    EXPECT_TRUE(contains(message, path + ": not a text OBJ file")) << message;
    EXPECT_TRUE(contains(read_error(dir.write("garbage.off", garbage)), "not a text OFF file"));
    const std::string ply = dir.write("garbage.ply", garbage);
    EXPECT_TRUE(contains(read_error(ply), "not a PLY file"));
}

TEST(PlyFiles, BinaryLittleAndBigEndianWithExtraProperties) {
    TempDir dir;
    for (bool big : {false, true}) {
        SCOPED_TRACE(big ? "big endian" : "little endian");
        const PolygonSoup soup = read_mesh_file(dir.write("b.ply", binary_ply(big, 2)));
        ASSERT_EQ(soup.positions.size(), 4u);
        EXPECT_EQ(soup.positions[3], Vec3(0, 1, 0.5));
        EXPECT_EQ(soup.sizes, (std::vector<int>{3, 3}));
        EXPECT_EQ(soup.indices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
    }
}

TEST(PlyFiles, TruncatedBinarySaysWhichElement) {
    TempDir dir;
    std::string data = binary_ply(false, 2);
    data.resize(data.size() - 13);  // cuts into the second face
    const std::string path = dir.write("x.ply", data);
    EXPECT_EQ(read_error(path), path + ": binary data ends early (face 1 of 2)");
}

TEST(PlyFiles, GarbageCountsAreRefusedBeforeAllocating) {
    TempDir dir;
    const std::string path = dir.write(
        "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n"
                    "property double x\nproperty double y\nproperty double z\nend_header\nabc");
    EXPECT_EQ(read_error(path), path + ": binary data ends early (vertex 0 of 100000000)");
    // A garbage list count inside the data.
    std::string data = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uint int vertex_indices\nend_header\n";
    data += std::string(36, '\0');
    data += std::string("\xff\xff\xff\x7f", 4) + std::string(12, '\0');
    EXPECT_TRUE(contains(read_error(dir.write("list.ply", data)), "binary data ends early (face 0 of 1)"));
}

// Regression (fuzz_ply, long run 2026-12-15: UBSan "3.00005e+22 is outside the range of
// representable values of type 'long long'"): list counts and indices are read as doubles and
// were cast to integers before their range was checked. Fails under the asan preset's UBSan
// without the fix (a Release build happens to give the same error).
TEST(PlyFiles, HugeNanAndFractionalListCountsAreRefusedBeforeAnyCast) {
    TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    const std::string huge = dir.write("huge.ply", head + "3e22 0 1 2\n");
    EXPECT_EQ(read_error(huge), huge + " line 13: list count '3e22' is not valid here");
    EXPECT_TRUE(contains(read_error(dir.write("nan.ply", head + "nan 0 1 2\n")), "list count 'nan'"));
    EXPECT_TRUE(contains(read_error(dir.write("half.ply", head + "2.5 0 1 2\n")), "list count '2.5'"));
    const std::string index = dir.write("index.ply", head + "3 0 1 1e30\n");
    EXPECT_TRUE(contains(read_error(index), "vertex index 1000000000000000019884624838656"))
        << read_error(index);
    // binary counts cannot be NaN or fractional: a list count type must be an integer type
    const std::string floats = dir.write(
        "f.ply", "ply\nformat binary_little_endian 1.0\nelement face 1\n"
                 "property list float int vertex_indices\nend_header\n");
    EXPECT_EQ(read_error(floats), floats + " line 4: bad list count type 'float'");
}

// Regression (fuzz_ply timeout, CI 2026-12-15): an element without properties takes no bytes,
// so a huge count of it used to loop for ever; a second vertex element is refused.
TEST(PlyFiles, ElementsWithoutPropertiesCostNothingWhateverTheirCount) {
    TempDir dir;
    std::string data = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement junk 999999999999999999\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    data.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const int corners[3] = {0, 1, 2};
    data += '\3';
    data.append(reinterpret_cast<const char*>(corners), sizeof corners);
    const auto start = std::chrono::steady_clock::now();
    const PolygonSoup soup = read_mesh_file(dir.write("junk.ply", data));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    EXPECT_EQ(soup.positions.size(), 3u);
    EXPECT_EQ(soup.indices, (std::vector<int>{0, 1, 2}));
    const std::string twice = dir.write(
        "twice.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                     "property float z\nelement vertex 0\nproperty float x\nproperty float y\n"
                     "property float z\nend_header\n");
    EXPECT_EQ(read_error(twice), twice + " line 7: a second vertex element");
}

TEST(PlyFiles, AsciiAndItsErrors) {
    TempDir dir;
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_index\n"
        "end_header\n";
    const PolygonSoup soup = read_mesh_file(dir.write("a.ply", head + "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 2 1 0\n"));
    EXPECT_EQ(soup.indices, (std::vector<int>{2, 1, 0}));
    const std::string short_line = dir.write("s.ply", head + "0 0 0 1\n1 0 0\n0 1 0 1\n3 2 1 0\n");
    EXPECT_EQ(read_error(short_line), short_line + " line 12: expected 4 values, got 3");
    const std::string range = dir.write("r.ply", head + "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 2 1 7\n");
    EXPECT_EQ(read_error(range),
              range + " line 14: face 0 has vertex index 7 out of range (file has 3 vertices)");
    const std::string ends = dir.write("e.ply", head + "0 0 0 1\n1 0 0 1\n");
    EXPECT_TRUE(contains(read_error(ends), ends + ": file ends after 2 of 3 vertex lines"));
    const std::string bad_type = dir.write("t.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty fancy x\nend_header\n");
    EXPECT_EQ(read_error(bad_type), bad_type + " line 4: unknown property type 'fancy'");
    const std::string no_end = dir.write("n.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
    EXPECT_TRUE(contains(read_error(no_end), "no end_header"));
    const std::string no_z = dir.write("z.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n");
    EXPECT_TRUE(contains(read_error(no_z), "line 3: vertex element has no 'z' property"));
}

TEST(MeshFiles, MissingFileAndUnknownExtension) {
    TempDir dir;
    const std::string missing = dir.file("missing.off");
    EXPECT_EQ(read_error(missing), missing + ": cannot open (No such file or directory)");
    EXPECT_TRUE(contains(read_error(dir.write("m.stl", "solid")), "unsupported mesh format '.stl'"));
    std::filesystem::create_directories(dir.file("folder.off"));
    EXPECT_TRUE(contains(read_error(dir.file("folder.off")), "is a folder"));
}

TEST(MeshFiles, NonManifoldFacesAreKeptForIntakeToName) {
    TempDir dir;
    write_mesh_file(dir.file("nm.obj"), fx::non_manifold_edge());
    const PolygonSoup soup = read_mesh_file(dir.file("nm.obj"));
    EXPECT_EQ(soup.sizes.size(), 3u);
    Report report;
    try {
        intake_polygons(soup, IntakeOptions{}, report);
        ADD_FAILURE() << "non-manifold edge accepted";
    } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), "faces 0, 1, 2"));
    }
}

TEST(MeshFiles, EveryBenchmarkMeshReadsAndPassesIntake) {
    const std::string psb = segtransfer::testing_files::psb_dir();
    if (psb.empty()) GTEST_SKIP() << "benchmark not unpacked in " SEGTRANSFER_SOURCE_DIR "/build/psb";
    int count = 0, with_zero_area = 0;
    for (const auto& entry : std::filesystem::directory_iterator(psb + "/off")) {
        const std::string path = entry.path().string();
        const PolygonSoup soup = read_mesh_file(path);
        Report report;
        Mesh mesh;
        try {
            mesh = intake_polygons(soup, IntakeOptions{}, report);
        } catch (const InputError& e) {
            // A few benchmark meshes have exactly degenerate triangles (351.off: 20 of them);
            // they must go through with drop_zero_area, and say so.
            ASSERT_TRUE(contains(e.what(), "has zero area")) << path << ": " << e.what();
            IntakeOptions options;
            options.drop_zero_area = true;
            mesh = intake_polygons(soup, options, report);
            EXPECT_TRUE(report.has("zero_area_face_dropped")) << path;
            ++with_zero_area;
        }
        EXPECT_GT(mesh.triangle_count(), 2000) << path;
        EXPECT_TRUE(mesh.stats.is_triangle_input) << path;
        EXPECT_EQ(mesh.polygon_count, static_cast<int>(soup.sizes.size())) << path;
        ++count;
    }
    EXPECT_GT(count, 0);
    EXPECT_LE(with_zero_area, 5);
}

TEST(MeshFiles, EveryTruncationIsAnIoErrorOrAValidPrefix) {
    TempDir dir;
    const PolygonSoup soup = mixed_soup();
    std::vector<std::pair<std::string, std::string>> files;
    for (const char* name : {"t.off", "t.obj", "t.ply"}) {
        write_mesh_file(dir.file(name), soup);
        std::ifstream in(dir.file(name), std::ios::binary);
        files.push_back({name, std::string(std::istreambuf_iterator<char>(in), {})});
    }
    files.push_back({"b.ply", binary_ply(false, 2)});
    // Every third cut, shifted per file, keeps the test fast while covering every kind of spot.
    std::size_t shift = 0;
    for (const auto& [name, bytes] : files)
        for (std::size_t n = shift++ % 3; n < bytes.size(); n += 3) {
            const std::string path = dir.write(name, bytes.substr(0, n));
            try {
                read_mesh_file(path);
            } catch (const IoError& e) {
                EXPECT_TRUE(contains(e.what(), path)) << e.what();
            } catch (const std::exception& e) {
                ADD_FAILURE() << name << " cut at " << n << ": " << e.what();
            }
        }
}
