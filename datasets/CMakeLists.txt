# Generators of assemblies with known structure (never data copied from ../shared).
add_library(archimedes_datasets STATIC
  src/enclosure.cc
  src/families.cc
  src/fasteners.cc
  src/pattern_wheel.cc
  src/primitives.cc
  src/real_cad.cc
  src/stability_cases.cc
  src/step_assembly.cc
  src/tessellated_step.cc
)
add_library(archimedes::datasets ALIAS archimedes_datasets)
target_include_directories(archimedes_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(archimedes_datasets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(archimedes_datasets SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(archimedes_datasets
  PUBLIC archimedes::model
  PRIVATE fmt::fmt TKXDESTEP TKXCAF TKLCAF TKCAF TKSTEP TKXSBase TKMesh TKBO TKPrim TKTopAlgo TKBRep TKG3d TKMath TKernel)
archimedes_target_defaults(archimedes_datasets)

add_executable(archimedes-datasets src/main.cc)
target_link_libraries(archimedes-datasets PRIVATE archimedes::datasets CLI11::CLI11 fmt::fmt)
archimedes_target_defaults(archimedes-datasets)
set_target_properties(archimedes-datasets PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
