#pragma once
//! \file report.h
//! What a stage did: warnings and skips with a code, the element and a sentence; per-stage
//! seconds; counters; and stage-specific data as JSON. Stages append here instead of printing.

#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace segtransfer {

//! One thing a user should know about: `code` is stable (tests and tools match on it),
//! `where` names the element (part "head", boundary 3, face 17), `message` is a sentence.
struct Warning {
    std::string code;
    std::string message;
    std::string where;
    bool skipped = false;  //!< true when the element was skipped (not just a caution)
};

//! Report of one transfer (or one stage run). Not thread-safe: one Report per target.
class Report {
public:
    void warn(std::string code, std::string message, std::string where = {});
    void skip(std::string code, std::string message, std::string where = {});
    void add_seconds(const std::string& stage, double seconds);
    void set_counter(const std::string& name, double value);
    void add_counter(const std::string& name, double value);

    //! True when a warning or skip with this code was recorded.
    bool has(const std::string& code) const;
    const std::vector<Warning>& warnings() const { return warnings_; }
    const std::map<std::string, double>& seconds() const { return seconds_; }
    const std::map<std::string, double>& counters() const { return counters_; }
    double seconds(const std::string& stage) const;
    double counter(const std::string& name) const;

    //! Stage-specific data (`data["align"]["rotation"]`, ...).
    nlohmann::json& data() { return data_; }
    const nlohmann::json& data() const { return data_; }

    //! Appends everything of `other`, prefixing nothing (stage names are already unique).
    void merge(const Report& other);
    //! Adds `other`'s stage times only (work done for a result that was not kept).
    void merge_seconds(const Report& other);
    nlohmann::json to_json() const;

private:
    std::vector<Warning> warnings_;
    std::map<std::string, double> seconds_;
    std::map<std::string, double> counters_;
    nlohmann::json data_ = nlohmann::json::object();
};

//! Adds the wall time between construction and destruction to report.seconds(stage).
class StageTimer {
public:
    StageTimer(Report& report, std::string stage);
    ~StageTimer();
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;
    double elapsed() const;

private:
    Report& report_;
    std::string stage_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace segtransfer
