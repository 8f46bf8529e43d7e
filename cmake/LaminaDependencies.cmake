# All dependencies are Debian packages (see README.md and scripts/setup.sh).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# PETSc's pkg-config file omits the HDF5 include directory that petscviewerhdf5.h needs.
find_path(LAMINA_HDF5_INCLUDE_DIR hdf5.h
  PATHS /usr/include/hdf5/openmpi NO_DEFAULT_PATH REQUIRED)
find_library(LAMINA_HDF5_LIBRARY NAMES hdf5_openmpi hdf5
  PATHS /usr/lib/x86_64-linux-gnu/hdf5/openmpi /usr/lib/x86_64-linux-gnu REQUIRED)

if(NOT TARGET Lamina::petsc)
  add_library(lamina_petsc_deps INTERFACE)
  target_link_libraries(lamina_petsc_deps INTERFACE PkgConfig::PETSC MPI::MPI_CXX MPI::MPI_C)
  target_include_directories(lamina_petsc_deps SYSTEM INTERFACE ${LAMINA_HDF5_INCLUDE_DIR})
  add_library(Lamina::petsc ALIAS lamina_petsc_deps)
endif()
