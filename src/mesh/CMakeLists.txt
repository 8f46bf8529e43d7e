file(GLOB LAMINA_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lamina_mesh ${LAMINA_MESH_SOURCES})
target_link_libraries(lamina_mesh PUBLIC lamina_base)
lamina_target_defaults(lamina_mesh)
