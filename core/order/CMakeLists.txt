# relayplan::order — tour solvers (Sect. 5.2.1) and cluster orders (Sect. 5.2).
relayplan_cc_library(NAME order
  HDRS
    tour_solver.h
    held_karp_tour_solver.h
    branch_and_bound_tour_solver.h
    local_search_tour_solver.h
    auto_tour_solver.h
    strategy.h
    cluster_costs.h
    cluster_order.h
    sequence_search.h
  SRCS
    tour_solver.cc
    held_karp_tour_solver.cc
    branch_and_bound_tour_solver.cc
    local_search_tour_solver.cc
    auto_tour_solver.cc
    strategy.cc
    cluster_costs.cc
    cluster_order.cc
    sequence_search.cc
  # core/relay/relay_tree.h holds plain value types only (no definitions are
  # needed), so the order library links the grid library it includes.
  DEPS relayplan::common relayplan::grid Eigen3::Eigen absl::status absl::statusor absl::strings absl::span)
