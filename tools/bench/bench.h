// `auvplan bench` / auvplan-bench: the fixed, seeded benchmark workload set
// (docs/performance.md). Host tool: allocates, prints, writes JSON.
#pragma once

#include <string>
#include <vector>

namespace auvplan::bench {

/// Runs the benchmark with command-line arguments (program name excluded).
/// Returns 0 on success, 1 when a workload failed or an incremental path
/// cost differed from the from-scratch baseline, 2 on bad usage.
int bench_command(const std::vector<std::string>& args);

}  // namespace auvplan::bench
