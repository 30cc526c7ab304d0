# A program built against the installed relayplan package:
#   cmake --install build --prefix /opt/relayplan
#   cmake -S examples/cpp -B example-build -DCMAKE_PREFIX_PATH=/opt/relayplan && cmake --build example-build
#   example-build/plan_office 127.0.0.1:50051 examples/curl/office_plan_request.json
cmake_minimum_required(VERSION 3.16)
project(relayplan_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(relayplan CONFIG REQUIRED)
add_executable(plan_office plan_office.cc)
target_link_libraries(plan_office PRIVATE relayplan::client)
