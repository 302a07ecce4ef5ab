#include "segtransfer/core/report.h"

namespace segtransfer {

void Report::warn(std::string code, std::string message, std::string where) {
    warnings_.push_back({std::move(code), std::move(message), std::move(where), false});
}

void Report::skip(std::string code, std::string message, std::string where) {
    warnings_.push_back({std::move(code), std::move(message), std::move(where), true});
}

void Report::add_seconds(const std::string& stage, double seconds) { seconds_[stage] += seconds; }
void Report::set_counter(const std::string& name, double value) { counters_[name] = value; }
void Report::add_counter(const std::string& name, double value) { counters_[name] += value; }

bool Report::has(const std::string& code) const {
    for (const auto& w : warnings_)
        if (w.code == code) return true;
    return false;
}

double Report::seconds(const std::string& stage) const {
    auto it = seconds_.find(stage);
    return it == seconds_.end() ? 0.0 : it->second;
}

double Report::counter(const std::string& name) const {
    auto it = counters_.find(name);
    return it == counters_.end() ? 0.0 : it->second;
}

void Report::merge(const Report& other) {
    warnings_.insert(warnings_.end(), other.warnings_.begin(), other.warnings_.end());
    merge_seconds(other);
    for (const auto& [k, v] : other.counters_) counters_[k] = v;
    for (const auto& [k, v] : other.data_.items()) data_[k] = v;
}

void Report::merge_seconds(const Report& other) {
    for (const auto& [k, v] : other.seconds_) seconds_[k] += v;
}

nlohmann::json Report::to_json() const {
    nlohmann::json out;
    out["warnings"] = nlohmann::json::array();
    for (const auto& w : warnings_)
        out["warnings"].push_back(
            {{"code", w.code}, {"message", w.message}, {"where", w.where}, {"skipped", w.skipped}});
    out["seconds"] = seconds_;
    out["counters"] = counters_;
    out["data"] = data_;
    return out;
}

StageTimer::StageTimer(Report& report, std::string stage)
    : report_(report), stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {}

StageTimer::~StageTimer() { report_.add_seconds(stage_, elapsed()); }

double StageTimer::elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace segtransfer
