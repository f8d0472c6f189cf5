// The node instantiated for the planners core ships, so that users (and the
// arm-none-eabi build) do not compile them again (extern template in
// planner_node.h). The planner-independent part is node_core.cpp.
#include "auvplan/node/planner_node.h"

namespace auvplan::node {

template class PlannerNode<GridPlanner<2, CostModel<2>, false>>;
template class PlannerNode<GridPlanner<3, CostModel<3>, false>>;
template class PlannerNode<GridPlanner<3, CostModel<3>, true>>;
template class PlannerNode<GridPlanner<3>>;

}  // namespace auvplan::node
