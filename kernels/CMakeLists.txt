# Pure compute kernels: no I/O, no global state. Each has a unit test in tests/unit.
add_library(archimedes_kernels STATIC
  src/closest_point.cc
  src/coaxial.cc
  src/contacts.cc
  src/depth_raster.cc
  src/directions.cc
  src/embree_scene.cc
  src/geometry_types.cc
  src/interference.cc
  src/mesh_topology.cc
  src/polygon.cc
  src/ray_sweep.cc
  src/static_equilibrium.cc
  src/surface_fit.cc
  src/translation_gap.cc
)
add_library(archimedes::kernels ALIAS archimedes_kernels)
# COIN-OR Clp solves the static-equilibrium linear programs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
target_include_directories(archimedes_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archimedes_kernels PUBLIC Eigen3::Eigen opencv_core PRIVATE embree opencv_imgproc PkgConfig::CLP)
archimedes_target_defaults(archimedes_kernels)
