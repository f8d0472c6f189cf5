// What PlannerNode asks of a planner type at compile time: whether its cost
// model has a current field, a threat radius, and whether its set_box /
// set_current only queue their work for step(n). Detection idioms only.
#pragma once

#include <type_traits>
#include <utility>

namespace auvplan::node {

namespace detail {

/// Whether the planner's cost model has a (uniform or per-cell) current field.
template <class P, class = void>
struct HasCurrentField : std::false_type {};
template <class P>
struct HasCurrentField<P,
                       std::void_t<decltype(std::declval<const P&>().cost().current().uniform())>>
    : std::true_type {};

/// Whether the cost model has an obstacle threat radius (CostParams::r_max).
template <class P, class = void>
struct HasThreat : std::false_type {};
template <class P>
struct HasThreat<P, std::void_t<decltype(std::declval<const P&>().cost().params().r_max)>>
    : std::true_type {};

/// Whether set_box / set_current only queue their work for step(n) (the
/// planner's kQueuedField), so that step's budget pays for it.
template <class P, class = void>
struct DefersChanges : std::false_type {};
template <class P>
struct DefersChanges<P, std::void_t<decltype(P::kQueuedField)>>
    : std::integral_constant<bool, P::kQueuedField> {};

}  // namespace detail

}  // namespace auvplan::node
