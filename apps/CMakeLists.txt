# The lamina command-line tool (owned by the CLI work; see apps/).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  file(GLOB LAMINA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(lamina_cli ${LAMINA_APP_SOURCES})
  set_target_properties(lamina_cli PROPERTIES OUTPUT_NAME lamina)
  target_link_libraries(lamina_cli PRIVATE Lamina::lamina)
  lamina_target_defaults(lamina_cli)
endif()
