# One test executable per module: <module>_test.cpp.
file(GLOB LAMINA_MESH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${LAMINA_MESH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  # GMP's rationals are the exact reference for the predicate tests.
  lamina_add_test(NAME mesh_${name} SOURCES ${src} LIBS lamina_mesh gmpxx gmp)
endforeach()
