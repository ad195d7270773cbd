# libFuzzer targets for the text readers (ARCHIMEDES_FUZZ=ON, clang). Every Archimedes target
# of such a build is instrumented (archimedes_target_defaults); these link libFuzzer's main.
set(ARCHIMEDES_FUZZ_READERS anf workcell plan_text costs_json costs_toml asm locations grasps manifest
                             mesh_obj mesh_stl mesh_ply mesh_gltf mesh_off
                             step_tessellated)
set(reader_number 1)
foreach(reader IN LISTS ARCHIMEDES_FUZZ_READERS)
  add_executable(fuzz_${reader} parsers_fuzz.cc)
  target_compile_definitions(fuzz_${reader} PRIVATE ARCHIMEDES_FUZZ_READER=${reader_number})
  target_link_libraries(fuzz_${reader} PRIVATE archimedes::pipelines archimedes::robot
                                               archimedes::planning archimedes::io)
  target_include_directories(fuzz_${reader} PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io's own headers
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  archimedes_target_defaults(fuzz_${reader})
  math(EXPR reader_number "${reader_number} + 1")
endforeach()
