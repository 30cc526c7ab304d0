# relayplan::team: which robots take part and which clusters the team can
# serve (DESIGN.md "Motion").
relayplan_cc_library(NAME team
  HDRS team_admission.h
  SRCS team_admission.cc
  DEPS relayplan::plan relayplan::relay relayplan::grid relayplan::common absl::status absl::span
  PRIVATE_DEPS absl::strings absl::flat_hash_map)
