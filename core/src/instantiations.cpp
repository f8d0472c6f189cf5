// Explicit instantiations of the common planners, so that the static library
// holds their code (for the symbol check and the embedded size report) and
// users of the defaults do not recompile them (grid_planner.h declares them
// extern).
#include "auvplan/core/cost_model.h"
#include "auvplan/core/grid_planner.h"

namespace auvplan {

template class GridPlanner<2>;
template class GridPlanner<3>;
template class GridPlanner<2, CostModel<2>, false>;
template class GridPlanner<3, CostModel<3>, false>;
template class GridPlanner<2, CostModel<2>, true>;
template class GridPlanner<3, CostModel<3>, true>;

}  // namespace auvplan
