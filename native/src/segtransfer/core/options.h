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
template <class T>
void apply_options(T& options, const nlohmann::json& j, const std::string& where) {
    if (j.is_null()) return;
    if (!j.is_object()) throw InputError("options '" + where + "' must be a JSON object");
    nlohmann::json merged = options;
    for (const auto& [key, value] : j.items()) {
        if (!merged.contains(key))
            throw InputError("unknown option '" + where + "." + key + "'");
        const auto& current = merged[key];
        const bool numeric_ok = current.is_number() && value.is_number() &&
                                !(current.is_number_integer() && !value.is_number_integer());
        if (!numeric_ok && current.type() != value.type())
            throw InputError("option '" + where + "." + key + "' must be a " +
                             std::string(current.type_name()) + ", got " + value.type_name());
        merged[key] = value;
    }
    try {
        options = merged.get<T>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError("option '" + where + "': " + e.what());
    }
}

}  // namespace segtransfer
