# relayplan::relay: maximum-connectivity relays, Voronoi-path chains, clusters
# (paper Sect. 4), fewest-hop clusters for goals beyond the team, and the
# independent tree validator.
relayplan_cc_library(NAME relay
  HDRS relay_tree.h relay_tree_builder.h relay_tree_validator.h fewest_hop_clusters.h
  SRCS relay_tree_builder.cc relay_tree_validator.cc fewest_hop_clusters.cc
  DEPS relayplan::grid relayplan::comm relayplan::fmm relayplan::common absl::status absl::statusor absl::span
  PRIVATE_DEPS absl::strings absl::str_format absl::flat_hash_map)
