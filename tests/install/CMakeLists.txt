# Installs the build into a temporary prefix and builds a tiny consumer
# against it (find_package(Lamina) and pkg-config). Needs the whole build.
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_CXX_COMPILER})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "install test passed"
  RUN_SERIAL TRUE)
