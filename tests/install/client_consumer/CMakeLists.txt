# An integrator of the client library only: find_package(relayplan
# COMPONENTS client) against the installed package (tests/install/check.sh).
cmake_minimum_required(VERSION 3.16)
project(relayplan_client_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(relayplan CONFIG REQUIRED COMPONENTS client)
if(TARGET relayplan::grid)
  message(FATAL_ERROR "COMPONENTS client loaded the core targets")
endif()
add_executable(client_consumer main.cc)
target_link_libraries(client_consumer PRIVATE relayplan::client)
