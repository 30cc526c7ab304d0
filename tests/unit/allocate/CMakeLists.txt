relayplan_cc_test(NAME allocate_linear_assignment_test
  SRCS linear_assignment_test.cc brute_force.h
  DEPS relayplan::allocate)
relayplan_cc_test(NAME allocate_relay_priority_test
  SRCS relay_priority_test.cc brute_force.h
  DEPS relayplan::allocate)
relayplan_cc_test(NAME allocate_reassign_test
  SRCS reassign_test.cc
  DEPS relayplan::allocate)
# The same tests on the portable scalar scan (the AVX2 kernel switched off),
# which must give the very same pairs.
relayplan_cc_test(NAME allocate_linear_assignment_scalar_test
  SRCS linear_assignment_test.cc brute_force.h ${PROJECT_SOURCE_DIR}/core/allocate/linear_assignment.cc
  DEPS relayplan::common Eigen3::Eigen absl::status absl::statusor absl::strings)
target_compile_definitions(allocate_linear_assignment_scalar_test PRIVATE RELAYPLAN_ALLOCATE_NO_SIMD)
