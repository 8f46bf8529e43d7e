# Operators over a distributed DMPlex, on 2 ranks (through tests/plex/mpi_main.cpp).
find_program(LAMINA_GMSH_EXE gmsh REQUIRED)
lamina_add_test(NAME coupling_reproject SOURCES reproject_test.cpp ${PROJECT_SOURCE_DIR}/tests/plex/mpi_main.cpp
  LIBS lamina_coupling NPROCS 2)
target_compile_definitions(coupling_reproject PRIVATE LAMINA_GMSH="${LAMINA_GMSH_EXE}")
# Serial modules of the coupling.
lamina_add_test(NAME coupling_transfer SOURCES transfer_test.cpp LIBS lamina_coupling)
lamina_add_test(NAME coupling_cycle SOURCES cycle_test.cpp LIBS lamina_coupling)
lamina_add_test(NAME coupling_adapt SOURCES adapt_test.cpp ${PROJECT_SOURCE_DIR}/tests/plex/mpi_main.cpp
  LIBS lamina_coupling NPROCS 2)
lamina_add_test(NAME coupling_plex_cycle SOURCES plex_cycle_test.cpp ${PROJECT_SOURCE_DIR}/tests/plex/mpi_main.cpp
  LIBS lamina_coupling NPROCS 2)
