# The installed package, consumed as an integrator would (check.sh): a
# core-only project and a client project against `cmake --install`.
add_test(NAME install_consumers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:relayctl>
          $<TARGET_FILE:relayplan-server> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install_consumers PROPERTIES TIMEOUT 900 LABELS integration)
