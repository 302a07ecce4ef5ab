#include "common.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/io.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <mutex>

namespace segtransfer::cli {

Mesh load_mesh(const std::string& path, const IntakeOptions& options, Report& report) {
    const PolygonSoup soup = read_mesh_file(path);
    try {
        return intake_polygons(soup, options, report);
    } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
    }
}

TransferOptions resolve_options(const std::string& preset, const std::vector<std::string>& sets,
                                const std::string& method, int jobs) {
    nlohmann::json j = preset.empty() ? nlohmann::json::object() : load_preset(preset);
    for (const auto& s : sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError("--set '" + s + "': expected KEY=VALUE (e.g. align.samples=4000)");
        const std::string key = s.substr(0, eq);
        const std::string text = s.substr(eq + 1);
        nlohmann::json value;
        try {
            value = nlohmann::json::parse(text);
        } catch (const nlohmann::json::parse_error&) {
            value = text;
        }
        // a.b.c=v sets {"a": {"b": {"c": v}}}, merged into what is there.
        nlohmann::json* node = &j;
        size_t start = 0;
        for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
            node = &(*node)[key.substr(start, dot - start)];
            start = dot + 1;
        }
        (*node)[key.substr(start)] = value;
    }
    if (!method.empty()) j["method"] = method;
    if (jobs >= 0) j["jobs"] = jobs;
    return options_from_json(j);
}

void OptionArgs::add_to(CLI::App& cmd) {
    std::string methods;
    for (const auto& m : transfer_methods()) methods += (methods.empty() ? "" : "|") + m;
    cmd.add_option("--method", method, "Transfer method: " + methods + " (default: the preset's)");
    cmd.add_option("--preset", preset,
                   "Preset name (presets/<name>.json) or a JSON file; keys = option names");
    cmd.add_option("--set", sets, "Override one option, e.g. --set align.samples=4000 (repeatable)");
    cmd.add_option("--jobs", jobs, "Targets processed at once (0 = one per core)");
}

ProgressCallback terminal_progress(const std::string& prefix) {
    if (!isatty(fileno(stderr))) return {};
    auto mutex = std::make_shared<std::mutex>();
    return [prefix, mutex](double fraction, const std::string& what) {
        std::lock_guard<std::mutex> lock(*mutex);
        std::fprintf(stderr, "\r\033[K%s %3.0f%% %s", prefix.c_str(), 100.0 * fraction,
                     what.c_str());
        if (fraction >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
}

std::vector<int> psb_category_ids(const std::filesystem::path& psb, const std::string& category) {
    std::vector<int> ids;
    const std::filesystem::path dir = psb / "labels" / category;
    if (!std::filesystem::is_directory(dir))
        throw InputError(dir.string() + ": no such category folder (is --psb the unpacked benchmark?)");
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        const auto us = name.find("_labels.txt");
        if (us == std::string::npos) continue;
        try {
            ids.push_back(std::stoi(name.substr(0, us)));
        } catch (const std::exception&) {
            // not a model's labels file
        }
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

std::string file_stem(const std::string& path) {
    return std::filesystem::path(path).stem().string();
}

}  // namespace segtransfer::cli
