# Google Benchmark binaries, one sub-folder per module; each binary is also a
# ctest smoke run (label "benchmark").
foreach(module grid fmm comm relay order allocate mission planner server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
