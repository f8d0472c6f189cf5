// Rendering a RunResult: the JSON object other tools read (docs/scenarios.md,
// docs/scenarios.md) and the human-readable summary. Host-only.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "run.h"
#include "scenario.h"

namespace auvplan::cli {

/// {"status", "initial", "executed", "replans"} (+ "error" unless ok).
/// Non-finite metrics become null. repair_stats: also "initial_expansions",
/// and each replan gives "rederived" and "field_changed" (ReplanRecord).
/// O(size of the result).
nlohmann::ordered_json run_json(const RunResult& r, bool repair_stats = false);

/// {"status": "invalid_input", "error": ...} for a scenario that did not load.
nlohmann::ordered_json error_json(const std::string& status, const std::string& error);

/// j.dump() for printing: bytes that are not UTF-8 (error messages and names
/// quote the input files) become U+FFFD instead of throwing type_error 316.
std::string json_text(const nlohmann::ordered_json& j);

/// The one-line legend printed under the summary's metrics table.
extern const char* const kMetricsLegend;

/// Multi-line text: status, plans, the executed path (abbreviated beyond 20
/// cells), metrics table with its legend, replans, unapplied events.
std::string run_summary(const Scenario& s, const RunResult& r);

}  // namespace auvplan::cli
