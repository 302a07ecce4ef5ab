// Regression tests for crashes, hangs and huge allocations found by the corpus and the fuzzers
// (docs/reliability.md lists them). Each names the input that found it.

#include "segtransfer/core/labels.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/transfer/pipeline.h"

#include "fixtures/broken_meshes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace segtransfer {
namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("segtransfer_regression_" + std::to_string(::getpid()) + "_" + name))
        .string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// corpus labels_huge_value: write_labels_txt made one list per label value up to the largest
// (2e9 lists, ~48 GB) before writing two parts.
TEST(Regression, WriteLabelsTxtWithASparseHugeLabelValueWritesOnlyTheUsedParts) {
    const std::string path = temp_path("sparse_labels.txt");
    Labels labels{{0, 2000000000, 0, -1}, {}};
    const auto start = std::chrono::steady_clock::now();
    write_labels_txt(path, labels);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    EXPECT_EQ(slurp(path), "part_0\n1 3\npart_2000000000\n2\n");
    const Labels back = read_labels_txt(path, 4);
    std::filesystem::remove(path);
    ASSERT_EQ(back.names.size(), 2u);
    EXPECT_EQ(back.ids, (std::vector<int>{0, 1, 0, -1}));
}

// corpus labels_huge_value: the JSON report looped over every value up to the largest label
// (2e9 iterations, a hang with a growing "parts_missing" list).
TEST(Regression, ReportOfASparseHugeLabelValueListsOnlyTheSourceParts) {
    Report report;
    const Mesh mesh = intake_polygons(fixtures::cube_quads(), {}, report);
    const Labels labels{{0, 0, 0, 0, 0, 2000000000}, {}};
    TargetResult result;
    result.ok = true;
    result.labels = {0, 0, 0, 0, 0, 0};
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json j = transfer_report_json(report, {result}, {"cube"}, labels);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    ASSERT_EQ(j["targets"].size(), 1u);
    EXPECT_EQ(j["targets"][0]["parts_missing"], nlohmann::json::array({2000000000}));
    EXPECT_EQ(j["targets"][0]["part_count"], 1);
}

}  // namespace
}  // namespace segtransfer
