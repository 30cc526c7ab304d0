# Google Benchmark binaries, one sub-folder per module; each binary is also a
# ctest smoke run (label "benchmark"). They share one main (benchmark_main.cc).
add_library(relayplan_benchmark_main STATIC benchmark_main.cc)
target_link_libraries(relayplan_benchmark_main PUBLIC relayplan::allocator_tuning benchmark::benchmark)
relayplan_warnings(relayplan_benchmark_main)

foreach(module grid fmm comm relay order allocate mission planner server client dispatch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
