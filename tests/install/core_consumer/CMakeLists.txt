# An integrator of the core only: find_package(relayplan COMPONENTS core)
# against the installed package (tests/install/check.sh configures it with
# protobuf, gRPC and prometheus made unfindable).
cmake_minimum_required(VERSION 3.16)
project(relayplan_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(relayplan CONFIG REQUIRED COMPONENTS core)
if(TARGET relayplan::client)
  message(FATAL_ERROR "COMPONENTS core loaded the client targets")
endif()
add_executable(core_consumer main.cc)
target_link_libraries(core_consumer PRIVATE relayplan::planner relayplan::grid)
