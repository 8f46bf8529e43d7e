find_program(LAMINA_GMSH_EXE gmsh REQUIRED)
set(LAMINA_M6_STEP ${PROJECT_SOURCE_DIR}/../shared/cases/onera-m6-sharp-te.stp CACHE FILEPATH "ONERA M6 STEP model for the cad tests")
set(LAMINA_UGAWG_DIR ${PROJECT_SOURCE_DIR}/../shared/cases/ugawg CACHE PATH "UGAWG adaptation benchmark inputs")
file(GLOB LAMINA_ADAPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${LAMINA_ADAPT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  lamina_add_test(NAME adapt_${name} SOURCES ${src} LIBS lamina_adapt)
  target_compile_definitions(adapt_${name} PRIVATE LAMINA_GMSH="${LAMINA_GMSH_EXE}" LAMINA_M6_STEP="${LAMINA_M6_STEP}"
    LAMINA_UGAWG_DIR="${LAMINA_UGAWG_DIR}")
endforeach()

# `lamina project` on the ONERA M6 STEP (meshed by gmsh at test time).
if(TARGET lamina_cli AND EXISTS ${LAMINA_M6_STEP})
  add_test(NAME adapt_project_m6_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/proj_cli_test.sh $<TARGET_FILE:lamina_cli> ${LAMINA_GMSH_EXE}
            ${LAMINA_M6_STEP} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/project_m6 ${MPIEXEC_EXECUTABLE})
  set_tests_properties(adapt_project_m6_cli PROPERTIES LABELS "cad" TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    PASS_REGULAR_EXPRESSION "project_m6: ok" FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
