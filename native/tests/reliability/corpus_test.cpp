// The bad-input corpus (<build>/corpus/manifest.json, written by tools/make_corpus.py)
// through file reading, intake and the whole transfer: each entry gets exactly its expected
// outcome, an error of the expected kind whose message names the problem, or a result with the
// expected warning codes. One test per entry; run under ASan + UBSan by tools/test.sh.

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/transfer/pipeline.h"

#include "fixtures/broken_meshes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace segtransfer {
namespace {

// Generated at build time by tools/make_corpus.py (native/tests/CMakeLists.txt), not committed.
const std::string kCorpus = std::string(SEGTRANSFER_BINARY_DIR) + "/corpus/";

// Codes a stage may add beyond the manifest's: an iteration bound that was hit is reported
// (issue 14, bounded work) but depends on the alignment's tuning, not on the hostile input.
const std::set<std::string> kAllowedExtra = {"icp_iteration_limit"};

const nlohmann::json& manifest() {
    static const nlohmann::json m = [] {
        std::ifstream in(kCorpus + "manifest.json");
        return in ? nlohmann::json::parse(in) : nlohmann::json{{"entries", nlohmann::json::array()}};
    }();
    return m;
}

std::vector<std::string> entry_names() {
    std::vector<std::string> names;
    for (const auto& e : manifest()["entries"]) names.push_back(e["name"]);
    return names;
}

const nlohmann::json& entry(const std::string& name) {
    for (const auto& e : manifest()["entries"])
        if (e["name"] == name) return e;
    throw std::runtime_error("no corpus entry " + name);
}

// "generate:grid:N" = an N x N grid of quads split into triangles (2 N^2), not committed.
PolygonSoup load_soup(const std::string& spec) {
    const std::string prefix = "generate:grid:";
    if (spec.rfind(prefix, 0) == 0) return fixtures::triangle_grid(std::stoi(spec.substr(prefix.size())));
    return read_mesh_file(kCorpus + spec);
}

struct Outcome {
    bool ok = false;
    std::string kind;     // io, input, cancelled, internal
    std::string message;
    std::set<std::string> warnings;         // intake + transfer
    std::set<std::string> intake_warnings;  // of the hostile mesh's intake alone
    std::vector<int> labels;
    int target_polygons = 0;
    std::set<int> source_values;
};

void add_codes(const Report& report, std::set<std::string>& codes) {
    for (const auto& w : report.warnings()) codes.insert(w.code);
}

Outcome run_entry(const nlohmann::json& e) {
    Outcome out;
    const bool as_target = e["role"] == "target";
    const TransferOptions options = options_from_json(e.value("options", nlohmann::json::object()));
    try {
        Report source_report, target_report, job_report;
        const std::string source_spec =
            as_target ? manifest()["source"]["mesh"].get<std::string>()
                      : e.value("mesh", manifest()["source"]["mesh"].get<std::string>());
        const std::string target_spec =
            as_target ? e["mesh"].get<std::string>() : manifest()["target"]["mesh"].get<std::string>();
        const Mesh source = intake_polygons(load_soup(source_spec), options.intake, source_report);
        const std::string labels_path =
            kCorpus + (as_target ? manifest()["source"]["labels"].get<std::string>()
                                 : e["labels"].get<std::string>());
        const Labels labels = read_labels_file(labels_path, source.polygon_count);
        const Mesh target = intake_polygons(load_soup(target_spec), options.intake, target_report);
        add_codes(as_target ? target_report : source_report, out.warnings);
        out.intake_warnings = out.warnings;
        out.target_polygons = target.polygon_count;
        out.source_values.insert(labels.ids.begin(), labels.ids.end());

        const auto results = transfer_labels(source, labels, {&target}, options, {}, job_report);
        const TargetResult& r = results.at(0);
        if (!r.ok) {
            out.kind = r.error_kind;
            out.message = r.error;
            return out;
        }
        add_codes(r.report, out.warnings);
        out.labels = r.labels;
        out.ok = true;
    } catch (const IoError& err) {
        out.kind = "io";
        out.message = err.what();
    } catch (const InputError& err) {
        out.kind = "input";
        out.message = err.what();
    }
    // Anything else (InternalError, std::exception, a crash) fails the test: never expected.
    return out;
}

class Corpus : public ::testing::TestWithParam<std::string> {};

TEST_P(Corpus, GivesItsExpectedOutcome) {
    const nlohmann::json& e = entry(GetParam());
    if (e.value("slow", false) && !std::getenv("SEGTRANSFER_SLOW"))
        GTEST_SKIP() << "slow entry: set SEGTRANSFER_SLOW=1 (docs/reliability.md)";
    SCOPED_TRACE(e["what"].get<std::string>());
    const Outcome out = run_entry(e);
    if (e["expect"] == "error") {
        ASSERT_FALSE(out.ok) << "expected an error, the transfer succeeded";
        EXPECT_EQ(out.kind, e["error_kind"].get<std::string>()) << out.message;
        EXPECT_TRUE(std::regex_search(out.message, std::regex(e["message"].get<std::string>())))
            << "message '" << out.message << "' does not match '" << e["message"] << "'";
        return;
    }
    ASSERT_TRUE(out.ok) << out.kind << " error: " << out.message;
    ASSERT_EQ(static_cast<int>(out.labels.size()), out.target_polygons);
    for (int v : out.labels)
        ASSERT_TRUE(v == kUnassigned || out.source_values.count(v)) << "label " << v << " is no source part";
    EXPECT_TRUE(std::any_of(out.labels.begin(), out.labels.end(), [](int v) { return v >= 0; }))
        << "no target face got a part";
    std::set<std::string> expected;
    for (const auto& w : e["warnings"]) expected.insert(w.get<std::string>());
    if (e.value("method_warnings", "") == "any") {
        // the method's own codes depend on its tuning; the intake's are the input's
        EXPECT_EQ(out.intake_warnings, expected);
        return;
    }
    std::set<std::string> got;
    for (const auto& c : out.warnings)
        if (!kAllowedExtra.count(c) || expected.count(c)) got.insert(c);
    EXPECT_EQ(got, expected);
}

INSTANTIATE_TEST_SUITE_P(Entries, Corpus, ::testing::ValuesIn(entry_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(CorpusManifest, HasAtLeastFortyEntriesWithFilesThatExist) {
    const auto& entries = manifest()["entries"];
    ASSERT_GE(entries.size(), 40u);
    std::set<std::string> names;
    for (const auto& e : entries) {
        EXPECT_TRUE(names.insert(e["name"].get<std::string>()).second) << e["name"];
        for (const char* key : {"mesh", "labels"})
            if (e.contains(key) && e[key].get<std::string>().rfind("generate:", 0) != 0)
                EXPECT_TRUE(std::ifstream(kCorpus + e[key].get<std::string>()).good()) << e[key];
    }
}

}  // namespace
}  // namespace segtransfer
