// fxr/io/json_io.hpp — JSON files (stats.json, reports, vector sidecars) through nlohmann-json,
// written atomically (alone, or staged in a run's OutputSet). Key order is stable:
// nlohmann::ordered_json keeps the order in which the program inserted the keys (fixed by the code,
// so identical runs give identical bytes); nlohmann::json sorts keys alphabetically. Non-finite
// numbers are written as null.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fxr/io/output_set.hpp"

namespace fxr {

// Pretty-printed with `indent` spaces and a final newline; invalid UTF-8 in strings is replaced
// (U+FFFD) rather than failing. Throws std::runtime_error naming the file.
void write_json(const std::string& path, const nlohmann::ordered_json& j, int indent = 2);
void write_json(const std::string& path, const nlohmann::json& j, int indent = 2);
void write_json(OutputSet& out, const std::string& path, const nlohmann::ordered_json& j,
                int indent = 2);
void write_json(OutputSet& out, const std::string& path, const nlohmann::json& j, int indent = 2);

// Parse a JSON file, keys in file order. Throws std::runtime_error naming the file.
nlohmann::ordered_json read_json(const std::string& path);

}  // namespace fxr
