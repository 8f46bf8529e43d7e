# CLI tests: tests/apps/cli_test.sh runs one case of lamina invocations and
# asserts exit codes and output. MPI cases run with 2 ranks.
if(NOT TARGET lamina_cli)
  return()
endif()
find_program(LAMINA_GMSH gmsh)
set(_cli_script ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
set(_cli_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
             "MPIEXEC=${MPIEXEC_EXECUTABLE}")
set(_cli_cases help check_box check_corrupt bad_options convert_roundtrip convert_h5 demo layers adapt cycle)
if(LAMINA_GMSH)
  list(APPEND _cli_cases gmsh normals)
  list(APPEND _cli_env "GMSH=${LAMINA_GMSH}")
endif()
foreach(case ${_cli_cases} mpi)
  add_test(NAME apps_cli_${case}
    COMMAND bash ${_cli_script} ${case} $<TARGET_FILE:lamina_cli> ${CMAKE_CURRENT_BINARY_DIR}/${case}
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(apps_cli_${case} PROPERTIES TIMEOUT 300 ENVIRONMENT "${_cli_env}"
    PASS_REGULAR_EXPRESSION "${case}: ok" FAIL_REGULAR_EXPRESSION "FAIL:")
endforeach()
set_tests_properties(apps_cli_mpi PROPERTIES PROCESSORS 2)
