# cmake --install: libraries, headers, the CLI, a CMake package (Lamina::lamina)
# and a pkg-config file (lamina.pc).
include(CMakePackageConfigHelpers)

set(LAMINA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Lamina
  CACHE STRING "Where LaminaConfig.cmake is installed (relative to the prefix)")

# Every lamina_<folder> library reachable from the umbrella target is
# installed with the headers of src/<folder>/.
function(lamina_collect_libs target out)
  set(found ${${out}})
  foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(deps ${target} ${prop})
    if(NOT deps)
      continue()
    endif()
    foreach(dep ${deps})
      if(dep MATCHES "^lamina_" AND TARGET ${dep} AND NOT dep STREQUAL "lamina_petsc_deps"
         AND NOT dep IN_LIST found)
        list(APPEND found ${dep})
        lamina_collect_libs(${dep} found)
      endif()
    endforeach()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
set(LAMINA_INSTALL_LIBS)
lamina_collect_libs(lamina LAMINA_INSTALL_LIBS)
foreach(lib ${LAMINA_INSTALL_LIBS})
  string(REGEX REPLACE "^lamina_" "" folder ${lib})
  file(GLOB _lamina_headers ${PROJECT_SOURCE_DIR}/src/${folder}/*.hpp)
  install(FILES ${_lamina_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lamina/${folder})
endforeach()

# Lamina::petsc (PETSc + MPI + the HDF5 include dir) is exported as an
# INTERFACE target; LaminaConfig.cmake recreates PkgConfig::PETSC and MPI.
set_target_properties(lamina_petsc_deps PROPERTIES EXPORT_NAME petsc)
install(TARGETS ${LAMINA_INSTALL_LIBS} lamina lamina_petsc_deps
  EXPORT LaminaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lamina)
if(TARGET lamina_cli)
  install(TARGETS lamina_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(EXPORT LaminaTargets NAMESPACE Lamina:: FILE LaminaTargets.cmake
  DESTINATION ${LAMINA_INSTALL_CMAKEDIR})
# pkg-config: static libraries, most dependent first.
set(LAMINA_PC_LIBS)
# Static libraries for a one-pass linker: dependents first, base last.
set(_lamina_low lamina_plex lamina_io lamina_mesh lamina_base)
set(_lamina_pc_order)
foreach(lib ${LAMINA_INSTALL_LIBS})
  if(NOT lib IN_LIST _lamina_low)
    list(APPEND _lamina_pc_order ${lib})
  endif()
endforeach()
# The umbrella lists folders from low to high: reversed, dependents come first.
list(REVERSE _lamina_pc_order)
list(APPEND _lamina_pc_order ${_lamina_low})
foreach(lib ${_lamina_pc_order})
  if(TARGET ${lib})
    get_target_property(_lamina_type ${lib} TYPE)
    if(NOT _lamina_type STREQUAL "INTERFACE_LIBRARY")
      string(APPEND LAMINA_PC_LIBS " -l${lib}")
    endif()
  endif()
endforeach()
# OpenCASCADE toolkits (TK*) of the geometry library, for static linking.
set(LAMINA_NEEDS_OPENCASCADE OFF)
if(TARGET lamina_geometry)
  set(LAMINA_NEEDS_OPENCASCADE ON)
  get_target_property(_lamina_geometry_libs lamina_geometry LINK_LIBRARIES)
  foreach(lib ${_lamina_geometry_libs})
    if(lib MATCHES "^TK")
      string(APPEND LAMINA_PC_LIBS " -l${lib}")
    endif()
  endforeach()
endif()
set(LAMINA_PC_HDF5_INCLUDE ${LAMINA_HDF5_INCLUDE_DIR})
# Relocatable: the prefix is found from the .pc file's own directory, so
# `cmake --install --prefix P` works for any P.
file(RELATIVE_PATH LAMINA_PC_RELATIVE_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/lamina.pc.in ${PROJECT_BINARY_DIR}/lamina.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/lamina.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/LaminaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/LaminaConfig.cmake INSTALL_DESTINATION ${LAMINA_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LaminaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/LaminaConfig.cmake ${PROJECT_BINARY_DIR}/LaminaConfigVersion.cmake
  DESTINATION ${LAMINA_INSTALL_CMAKEDIR})

