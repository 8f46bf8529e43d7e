file(GLOB LAMINA_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lamina_geometry ${LAMINA_GEOMETRY_SOURCES})
target_link_libraries(lamina_geometry PUBLIC lamina_mesh)
lamina_target_defaults(lamina_geometry)

# OpenCASCADE 7.6 (Debian libocct-*-dev). Its headers are only included by
# occ*.cpp (occ.hpp is OCC-free), as SYSTEM so -Werror stays on for our code.
find_package(OpenCASCADE REQUIRED CONFIG
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/opencascade)
target_include_directories(lamina_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(lamina_geometry PRIVATE
  TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase TKShHealing TKMesh TKTopAlgo
  TKBRep TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel)
