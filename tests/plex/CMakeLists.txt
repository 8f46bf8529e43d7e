# DMPlex bridge tests. They all run through mpi_main.cpp (PETSc initialised,
# failures on any rank fail the run). MPI tests go through lamina_add_test
# (which links no main for NPROCS > 1); serial ones through plex_add_serial_test.
function(plex_add_serial_test name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_main.cpp)
  target_link_libraries(${name} PRIVATE lamina_plex GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    LAMINA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LAMINA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  lamina_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()

plex_add_serial_test(plex_convert convert_test.cpp)
plex_add_serial_test(plex_h5 h5_test.cpp)
lamina_add_test(NAME plex_distributed SOURCES distributed_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 2)
lamina_add_test(NAME plex_balance SOURCES balance_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 2)
lamina_add_test(NAME plex_balance_3 SOURCES balance_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 3)
lamina_add_test(NAME plex_rounds SOURCES rounds_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 2)
lamina_add_test(NAME plex_broadcast SOURCES broadcast_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 2)
lamina_add_test(NAME plex_fields SOURCES fields_test.cpp mpi_main.cpp LIBS lamina_plex NPROCS 2)
# Boundary layers (sphere case) through DMPlexCreateGmshFromFile and HDF5.
plex_add_serial_test(plex_layers layers_plex_test.cpp)
target_link_libraries(plex_layers PRIVATE lamina_layers)
