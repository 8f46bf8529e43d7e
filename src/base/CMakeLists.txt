add_library(lamina_base log.cpp)
target_include_directories(lamina_base PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lamina>)
target_link_libraries(lamina_base PUBLIC Threads::Threads)
lamina_target_defaults(lamina_base)
