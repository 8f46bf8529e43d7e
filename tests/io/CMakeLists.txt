# One test executable per module: <module>_test.cpp.
file(GLOB LAMINA_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${LAMINA_IO_TESTS})
  get_filename_component(name ${src} NAME_WE)
  lamina_add_test(NAME io_${name} SOURCES ${src} LIBS lamina_io)
endforeach()
