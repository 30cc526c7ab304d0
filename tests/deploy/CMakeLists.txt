# Offline check of deploy/: kustomize render, Kubernetes schema (npm
# kubernetes-models, pinned by package-lock.json), nginx/haproxy config syntax,
# and map affinity + failover through the local nginx config in front of three
# real relayplan-server processes. A part whose tool is missing is skipped with
# a message (see check.sh); when every part is skipped the script exits 77 and
# ctest reports the test as skipped. RELAYPLAN_DEPLOY_STRICT=1 turns skips into
# failures.
add_test(NAME deploy_manifests
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check.sh --server $<TARGET_FILE:relayplan-server>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_manifests PROPERTIES
  LABELS deploy
  TIMEOUT 180
  SKIP_RETURN_CODE 77)
