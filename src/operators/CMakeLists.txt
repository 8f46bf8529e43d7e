file(GLOB LAMINA_OPERATORS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lamina_operators ${LAMINA_OPERATORS_SOURCES})
target_link_libraries(lamina_operators PUBLIC lamina_mesh lamina_geometry)
lamina_target_defaults(lamina_operators)
