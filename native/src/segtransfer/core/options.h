#pragma once
//! \file options.h
//! Reading stage Options structs from JSON (presets, CLI, Python, the add-on) with clear errors.
//! A stage declares its struct with NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT; keys are
//! the field names; defaults live only in the struct's initialisers.

#include "segtransfer/core/errors.h"

#include <nlohmann/json.hpp>

#include <string>

namespace segtransfer {

//! Overwrites the fields of `options` named in `j` (an object); unknown keys and values of the
//! wrong type are an InputError naming `where.key`.
//! Nested option structs (an object inside an object) are merged key by key, so
//! {"snakes": {"alpha": 1}} changes one field of the nested struct and keeps the others.
inline void merge_options_json(nlohmann::json& merged, const nlohmann::json& j,
                               const std::string& where) {
    if (!j.is_object()) throw InputError("options '" + where + "' must be a JSON object");
    for (const auto& [key, value] : j.items()) {
        if (!merged.contains(key))
            throw InputError("unknown option '" + where + "." + key + "'");
        auto& current = merged[key];
        if (current.is_object()) {
            merge_options_json(current, value, where + "." + key);
            continue;
        }
        const bool numeric_ok = current.is_number() && value.is_number() &&
                                !(current.is_number_integer() && !value.is_number_integer());
        if (!numeric_ok && current.type() != value.type())
            throw InputError("option '" + where + "." + key + "' must be a " +
                             std::string(current.type_name()) + ", got " + value.type_name());
        current = value;
    }
}

template <class T>
void apply_options(T& options, const nlohmann::json& j, const std::string& where) {
    if (j.is_null()) return;
    if (!j.is_object()) throw InputError("options '" + where + "' must be a JSON object");
    nlohmann::json merged = options;
    merge_options_json(merged, j, where);
    try {
        options = merged.get<T>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError("option '" + where + "': " + e.what());
    }
}

}  // namespace segtransfer
