#pragma once
// Helpers of the mesh tests: a fresh temporary folder per test, raw file writes, psb lookup,
// intake with the default options, substring test.

#include "segtransfer/core/report.h"
#include "segtransfer/mesh/intake.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace segtransfer::testing_files {

class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                ("segtransfer_mesh_" + std::string(info->test_suite_name()) + "_" + info->name() +
                 "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() { std::filesystem::remove_all(path_); }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string write(const std::string& name, const std::string& bytes) const {
        std::ofstream out(file(name), std::ios::binary);
        out << bytes;
        return file(name);
    }

private:
    std::filesystem::path path_;
};

//! The unpacked benchmark (off/, seg/, labels/) or "" when it is absent.
inline std::string psb_dir() {
    const std::filesystem::path dir = std::filesystem::path(SEGTRANSFER_SOURCE_DIR) / "build" / "psb";
    return std::filesystem::is_directory(dir / "off") ? dir.string() : std::string();
}

//! The intake with `options` (default ones), its warnings in `report` or dropped.
inline Mesh intake(const PolygonSoup& soup, Report& report, const IntakeOptions& options = {}) {
    return intake_polygons(soup, options, report);
}
inline Mesh intake(const PolygonSoup& soup) {
    Report report;
    return intake(soup, report);
}

inline bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

}  // namespace segtransfer::testing_files
