# One sub-folder per stage; dependencies run one way:
# common -> grid -> {fmm, comm} -> relay -> order -> {allocate, travel} -> plan (mission/plan.h) -> team -> mission
# -> {planner, vda5050}
foreach(module common grid fmm comm relay order allocate travel mission team planner vda5050)
  add_subdirectory(${module})
endforeach()
