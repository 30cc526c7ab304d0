# relayplan::fmm — Fast Marching, obstacle distance, path descent, field cache.
relayplan_cc_library(NAME fmm
  HDRS fast_marching.h obstacle_distance.h path_descent.h field_cache.h
  SRCS fast_marching.cc obstacle_distance.cc path_descent.cc field_cache.cc
  DEPS relayplan::grid relayplan::common absl::status absl::statusor absl::span absl::strings absl::hash
       Threads::Threads
  PRIVATE_DEPS absl::flat_hash_map)
# The square root in the upwind update needs no errno handling.
target_compile_options(relayplan_fmm PRIVATE -fno-math-errno)
