# Orchestration (plan, batch, family, program) and the command line.
# MPI (Debian's Open MPI) for `batch --mpi`; without it the option says it is missing.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  set(ARCHIMEDES_BATCH_MPI src/batch_mpi.cc)
else()
  set(ARCHIMEDES_BATCH_MPI src/batch_no_mpi.cc)
  message(STATUS "MPI not found: batch --mpi is not available")
endif()
add_library(archimedes_pipelines STATIC src/plan.cc src/batch.cc src/family.cc src/program.cc ${ARCHIMEDES_BATCH_MPI})
add_library(archimedes::pipelines ALIAS archimedes_pipelines)
target_include_directories(archimedes_pipelines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archimedes_pipelines
  PUBLIC archimedes::io archimedes::checks archimedes::outputs archimedes::planning archimedes::stability archimedes::model
  PRIVATE archimedes::kernels archimedes::reports archimedes::robot archimedes::datasets fmt::fmt
          nlohmann_json::nlohmann_json)
target_compile_definitions(archimedes_pipelines PRIVATE ARCHIMEDES_VERSION="${PROJECT_VERSION}")
if(MPI_C_FOUND)
  target_link_libraries(archimedes_pipelines PRIVATE MPI::MPI_C)
  # The C API only: no deprecated C++ bindings.
  target_compile_definitions(archimedes_pipelines PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
archimedes_target_defaults(archimedes_pipelines)

add_executable(archimedes src/main.cc)
target_link_libraries(archimedes PRIVATE archimedes::pipelines CLI11::CLI11 fmt::fmt)
archimedes_target_defaults(archimedes)
set_target_properties(archimedes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
