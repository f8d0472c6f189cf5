// A planner together with the arena memory it was initialised in, for the
// tests that build many planners (random maps, fresh-plan references).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>

namespace auvplan_test {

template <class P>
struct Owned {
  std::vector<std::uint8_t> memory;
  auvplan::Arena arena;
  std::unique_ptr<P> p = std::make_unique<P>();
  auvplan::Status init(const auvplan::PlannerConfig& cfg, const typename P::CostParams& params) {
    memory.assign(P::bytes_required(cfg, params), 0);
    arena = auvplan::Arena(memory.data(), memory.size());
    return p->init(arena, cfg, params);
  }
};

}  // namespace auvplan_test
