find_package(GTest REQUIRED)
include(GoogleTest)

add_library(archimedes_test_support STATIC support/test_support.cc)
target_include_directories(archimedes_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(archimedes_test_support PUBLIC GTest::gtest archimedes::model
                                              PRIVATE hdf5::hdf5_cpp hdf5::hdf5)
target_compile_definitions(archimedes_test_support PRIVATE
  ARCHIMEDES_CLI="$<TARGET_FILE:archimedes>"
  ARCHIMEDES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
archimedes_target_defaults(archimedes_test_support)

# One executable per area; every test is registered with CTest by gtest_discover_tests.
function(archimedes_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE archimedes_test_support GTest::gtest_main)
  archimedes_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

archimedes_test(kernels_test unit/kernels_test.cc)
target_link_libraries(kernels_test PRIVATE archimedes::kernels archimedes::datasets)

archimedes_test(stability_test unit/stability_test.cc)
target_link_libraries(stability_test PRIVATE archimedes::kernels)

archimedes_test(stability_cases_test integration/stability_cases_test.cc)
target_link_libraries(stability_cases_test PRIVATE archimedes::pipelines archimedes::datasets fmt::fmt)
add_dependencies(stability_cases_test archimedes)

archimedes_test(model_test unit/model_test.cc unit/declarations_test.cc)
target_link_libraries(model_test PRIVATE archimedes::io archimedes::model)
target_include_directories(model_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

archimedes_test(readers_test integration/readers_test.cc)
target_link_libraries(readers_test PRIVATE archimedes::io archimedes::checks archimedes::datasets
                                          archimedes::kernels)

archimedes_test(cli_test integration/cli_test.cc)
target_link_libraries(cli_test PRIVATE archimedes::datasets)
add_dependencies(cli_test archimedes)

archimedes_test(removability_test unit/removability_test.cc)
target_link_libraries(removability_test PRIVATE archimedes::blocking archimedes::io archimedes::checks
                                                archimedes::datasets archimedes::kernels archimedes::motions)

archimedes_test(planning_test unit/planning_test.cc)
target_link_libraries(planning_test PRIVATE archimedes::planning)

archimedes_test(sequences_test integration/sequences_test.cc)
target_link_libraries(sequences_test PRIVATE archimedes::pipelines archimedes::planning archimedes::datasets)

archimedes_test(cli_sequences_test integration/cli_sequences_test.cc)
target_link_libraries(cli_sequences_test PRIVATE archimedes::datasets)
add_dependencies(cli_sequences_test archimedes)

archimedes_test(report_test unit/report_test.cc)
target_link_libraries(report_test PRIVATE archimedes::reports archimedes::pipelines archimedes::datasets
                                          nlohmann_json::nlohmann_json)
target_include_directories(report_test PRIVATE ${PROJECT_SOURCE_DIR}/reports/src)

# The report in a real browser: Debian's Chromium driven by playwright-core (npm, installed by
# scripts/setup into tests/browser). Skips (exit 77) with a message when either is missing.
find_program(ARCHIMEDES_NODE node)
if(ARCHIMEDES_NODE)
  add_test(NAME ReportInBrowser
           COMMAND ${ARCHIMEDES_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.mjs
                   --cli $<TARGET_FILE:archimedes> --datasets $<TARGET_FILE:archimedes-datasets>
                   --source ${PROJECT_SOURCE_DIR} --artifacts ${PROJECT_BINARY_DIR}/browser-artifacts)
  set_tests_properties(ReportInBrowser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
else()
  message(STATUS "node not found: the browser test of the report is not registered")
endif()

archimedes_test(batch_test integration/batch_test.cc)
target_link_libraries(batch_test PRIVATE archimedes::datasets hdf5::hdf5_cpp hdf5::hdf5)
target_compile_definitions(batch_test PRIVATE ARCHIMEDES_CLI_PATH="$<TARGET_FILE:archimedes>")
add_dependencies(batch_test archimedes)

archimedes_test(robot_test unit/robot_test.cc)
target_link_libraries(robot_test PRIVATE archimedes::robot archimedes::datasets fmt::fmt)
target_compile_definitions(robot_test PRIVATE ARCHIMEDES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(robot_test archimedes)

archimedes_test(real_cad_test integration/real_cad_test.cc)
target_link_libraries(real_cad_test PRIVATE archimedes::pipelines archimedes::datasets)

# The console examples of README.md and docs/*.md, run and compared.
archimedes_test(docs_test integration/docs_test.cc)
target_compile_definitions(docs_test PRIVATE ARCHIMEDES_CLI="$<TARGET_FILE:archimedes>"
                                             ARCHIMEDES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(docs_test archimedes archimedes-datasets)
