// fxr/pipeline/stats_json.hpp — the statistics of a run as JSON (stats.json): one section per
// block that ran, each counter with its name, plus derived rates (gem5-style formulas).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fxr/pipeline/pipeline.hpp"

namespace fxr {

// A statistics struct's counters as a JSON object, in its field table's order
// (fxr/common/fields.hpp): every counter the struct has, by its name.
template <class S>
nlohmann::ordered_json counters_to_json(const S& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const CounterField<S>& f : fields_of<S>())
    j[f.name] = s.*f.member;
  return j;
}

// stats.json's "stats" object: a section per block (its counters, then derived ratios); the
// vertex-lighting and interpolator sections only when those units ran.
nlohmann::ordered_json stats_to_json(const PipelineStats& s);
nlohmann::ordered_json budgets_to_json(const Budgets& b);

// The tables as text, one line per entry (what `fxraster info --fields` prints): every precision
// key with its range or choices, unit and meaning; every counter of a section with its unit and
// meaning.
std::string precision_keys_reference();
std::string pipeline_counters_reference();  // the sections of stats_to_json
std::string field_row(const std::string& key, const char* unit, const char* desc);
template <class S>
std::string counters_reference(const std::string& section) {
  std::string out;
  for (const CounterField<S>& f : fields_of<S>())
    out += field_row(section + "." + f.name, f.unit, f.desc);
  return out;
}
nlohmann::ordered_json precision_to_json(const PrecisionConfig& p);

}  // namespace fxr
