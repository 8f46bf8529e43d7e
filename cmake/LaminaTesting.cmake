# lamina_add_test(NAME name SOURCES a.cpp ... [LIBS lib ...] [NPROCS n])
# Serial tests are GoogleTest executables discovered case by case.
# MPI tests (NPROCS > 1) run under mpiexec with that many ranks and are
# registered with PROCESSORS n, so a plain `ctest` runs them too.
find_package(GTest REQUIRED)
include(GoogleTest)

set(LAMINA_MPIEXEC_FLAGS --oversubscribe CACHE STRING "Extra mpiexec flags for MPI tests")

function(lamina_add_test)
  cmake_parse_arguments(T "" "NAME;NPROCS;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_NPROCS)
    set(T_NPROCS 1)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest)
  target_compile_definitions(${T_NAME} PRIVATE
    LAMINA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LAMINA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  lamina_target_defaults(${T_NAME})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(T_NPROCS GREATER 1)
    add_test(NAME ${T_NAME}
      COMMAND ${MPIEXEC_EXECUTABLE} ${LAMINA_MPIEXEC_FLAGS} ${MPIEXEC_NUMPROC_FLAG} ${T_NPROCS}
              $<TARGET_FILE:${T_NAME}>)
    set_tests_properties(${T_NAME} PROPERTIES PROCESSORS ${T_NPROCS} TIMEOUT ${T_TIMEOUT}
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  else()
    target_link_libraries(${T_NAME} PRIVATE GTest::gtest_main)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT ${T_TIMEOUT}
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endfunction()
