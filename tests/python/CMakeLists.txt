# The Python client package (client/python) and everything driven from Python:
# pip-installs the package from the source folder into the build tree
# (no network: --no-build-isolation, Debian's setuptools and grpc_tools),
# then runs pytest (Debian python3-pytest) against real servers on
# loopback ports. /usr/bin/python3, not a pyenv python (ECOSYSTEM.md).
set(RELAYPLAN_PYTHON /usr/bin/python3)
set(RELAYPLAN_PYTHON_SITE ${CMAKE_BINARY_DIR}/python-site)

add_test(NAME python_package_install
  COMMAND ${RELAYPLAN_PYTHON} -m pip install --quiet --no-build-isolation --no-deps --no-index --upgrade
          --target ${RELAYPLAN_PYTHON_SITE} ${PROJECT_SOURCE_DIR}/client/python)
set_tests_properties(python_package_install PROPERTIES LABELS integration TIMEOUT 120
  FIXTURES_SETUP relayplan_python)

# relayplan_pytest(NAME name FILES test_x.py ... [DEPENDS targets])
function(relayplan_pytest)
  cmake_parse_arguments(ARG "" "NAME" "FILES;DEPENDS" ${ARGN})
  set(files)
  foreach(file ${ARG_FILES})
    list(APPEND files ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  endforeach()
  add_test(NAME ${ARG_NAME}
    COMMAND ${RELAYPLAN_PYTHON} -m pytest -p no:cacheprovider -q ${files}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS integration TIMEOUT 300
    FIXTURES_REQUIRED relayplan_python
    ENVIRONMENT "PYTHONPATH=${RELAYPLAN_PYTHON_SITE};PYTHONDONTWRITEBYTECODE=1;RELAYPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};RELAYPLAN_SERVER_BINARY=$<TARGET_FILE:relayplan-server>;RELAYCTL_BINARY=$<TARGET_FILE:relayctl>;RELAYPLAN_BINARY_DIR=${CMAKE_BINARY_DIR}")
endfunction()

relayplan_pytest(NAME python_client_pytest FILES test_client.py test_maps.py)
relayplan_pytest(NAME http_gateway_pytest FILES test_http.py)
relayplan_pytest(NAME plan_viewer_chromium_test FILES test_viewer.py)
relayplan_pytest(NAME examples_test FILES test_examples.py)

# tests/eval/plot.py on hand-made CSV files (matplotlib and pytest from Debian;
# needs neither the package nor a server).
add_test(NAME eval_plot_pytest
  COMMAND ${RELAYPLAN_PYTHON} -m pytest -p no:cacheprovider -q ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_plot.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(eval_plot_pytest PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;RELAYPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
