# libFuzzer targets (clang only; configured by tests/fuzz/run.sh with
# -DRELAYPLAN_FUZZ=ON in build-fuzz/). Each links libFuzzer's main.
function(relayplan_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  relayplan_warnings(${name})
endfunction()

relayplan_fuzzer(fuzz_ros_yaml ros_yaml_fuzzer.cc)
target_link_libraries(fuzz_ros_yaml PRIVATE relayplan::grid)
relayplan_fuzzer(fuzz_image image_fuzzer.cc)
target_link_libraries(fuzz_image PRIVATE relayplan::grid)
relayplan_fuzzer(fuzz_movingai movingai_fuzzer.cc)
target_link_libraries(fuzz_movingai PRIVATE relayplan::grid)
relayplan_fuzzer(fuzz_request request_fuzzer.cc)
target_link_libraries(fuzz_request PRIVATE relayplan::server_components)

# Writes the request seeds (not a fuzzer).
add_executable(fuzz_request_seeds request_seeds.cc)
target_link_libraries(fuzz_request_seeds PRIVATE relayplan::planner relayplan::api relayplan::proto)
