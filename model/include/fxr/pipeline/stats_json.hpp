// fxr/pipeline/stats_json.hpp — the statistics of a run as JSON (stats.json): one section per
// block that ran, each counter with its name, plus derived rates (gem5-style formulas).
#pragma once

#include <nlohmann/json.hpp>

#include "fxr/pipeline/pipeline.hpp"

namespace fxr {

nlohmann::ordered_json stats_to_json(const PipelineStats& s);
nlohmann::ordered_json budgets_to_json(const Budgets& b);
nlohmann::ordered_json precision_to_json(const PrecisionConfig& p);

}  // namespace fxr
