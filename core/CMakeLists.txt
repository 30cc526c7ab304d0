# One sub-folder per stage; dependencies run one way:
# common -> grid -> {fmm, comm} -> relay -> order -> {allocate, travel} -> plan (mission/plan.h)
# -> {team, task_graph (mission/task_graph.h)} -> mission -> planner; plan + task_graph -> vda5050
# (vda5050, and so proto/api, do not link the executor)

foreach(module common grid fmm comm relay order allocate travel mission team planner vda5050)
  add_subdirectory(${module})
endforeach()
