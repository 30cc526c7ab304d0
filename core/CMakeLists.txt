# One sub-folder per stage; dependencies run one way:
# common -> grid -> {fmm, comm} -> relay -> order -> allocate -> plan (mission/plan.h) -> team -> mission
# -> planner
foreach(module common grid fmm comm relay order allocate mission team planner)
  add_subdirectory(${module})
endforeach()
