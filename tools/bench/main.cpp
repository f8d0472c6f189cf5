// auvplan-bench: the benchmark as its own program (also `auvplan bench`).
#include <string>
#include <vector>

#include "bench.h"

int main(int argc, char** argv) {
  return auvplan::bench::bench_command(std::vector<std::string>(argv + 1, argv + argc));
}
