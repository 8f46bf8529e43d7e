file(GLOB LAMINA_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lamina_io ${LAMINA_IO_SOURCES})
target_link_libraries(lamina_io PUBLIC lamina_mesh)
lamina_target_defaults(lamina_io)
