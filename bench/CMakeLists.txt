# Benchmarks: executables run by hand, figures recorded in the README (not tests).
find_package(fcl 0.7 REQUIRED)
add_executable(removability_bench removability_bench.cc)
target_link_libraries(removability_bench PRIVATE archimedes::blocking archimedes::io
                      archimedes::checks archimedes::datasets archimedes::kernels fcl fmt::fmt)
target_compile_definitions(removability_bench PRIVATE ARCHIMEDES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The exact clipping check the tests hold the relation to, as a second baseline.
target_include_directories(removability_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
archimedes_target_defaults(removability_bench)
set_target_properties(removability_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(sequences_bench sequences_bench.cc)
target_link_libraries(sequences_bench PRIVATE archimedes::planning archimedes::blocking archimedes::io
                      archimedes::checks archimedes::datasets archimedes::kernels fmt::fmt)
archimedes_target_defaults(sequences_bench)
set_target_properties(sequences_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(batch_bench batch_bench.cc)
target_link_libraries(batch_bench PRIVATE archimedes::pipelines archimedes::datasets fmt::fmt)
archimedes_target_defaults(batch_bench)
set_target_properties(batch_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
