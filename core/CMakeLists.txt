# One sub-folder per stage; dependencies run one way:
# common -> grid -> {fmm, comm} -> relay -> order -> allocate -> mission -> {team -> planner, vda5050}
foreach(module common grid fmm comm relay order allocate mission team planner vda5050)
  add_subdirectory(${module})
endforeach()
