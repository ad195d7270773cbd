# The library: core (errors, diagnostics, parallel backend), model, io, checks, outputs.
set(ARCHIMEDES_PUBLIC_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(archimedes_model STATIC
  core/base64.cc
  core/diagnostics.cc
  core/error.cc
  core/memory.cc
  core/names.cc
  core/parallel.cc
  model/assembly.cc
  model/declarations.cc
  model/mesh.cc
  model/part_scenes.cc
  model/pose.cc
  model/translated_pairs.cc
  model/units.cc
  model/workcell.cc
)
add_library(archimedes::model ALIAS archimedes_model)
target_include_directories(archimedes_model PUBLIC ${ARCHIMEDES_PUBLIC_INCLUDE})
target_link_libraries(archimedes_model PUBLIC archimedes::kernels Eigen3::Eigen
                                       PRIVATE TBB::tbb fmt::fmt)
archimedes_target_defaults(archimedes_model)

add_library(archimedes_io STATIC
  io/asm_file.cc
  io/assembly_loader.cc
  io/declaration_files.cc
  io/mesh_file.cc
  io/obj_file.cc
  io/step_file.cc
  io/step_part21.cc
  io/step_tessellated.cc
  io/text_lines.cc
)
add_library(archimedes::io ALIAS archimedes_io)
target_include_directories(archimedes_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(archimedes_io
  PUBLIC archimedes::model
  PRIVATE archimedes::kernels fmt::fmt nlohmann_json::nlohmann_json assimp::assimp
          TKXDESTEP TKXCAF TKSTEP TKXSBase TKLCAF TKCAF TKMesh TKTopAlgo TKBRep TKG3d
          TKMath TKernel)
target_include_directories(archimedes_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# As Debian's OpenCASCADE is built: OCC_CATCH_SIGNALS turns a fault inside the STEP reader
# into a Standard_Failure (io/step_file.cc).
target_compile_definitions(archimedes_io PRIVATE OCC_CONVERT_SIGNALS)
archimedes_target_defaults(archimedes_io)

add_library(archimedes_checks STATIC checks/validate.cc)
add_library(archimedes::checks ALIAS archimedes_checks)
target_link_libraries(archimedes_checks PUBLIC archimedes::model
                                        PRIVATE archimedes::kernels fmt::fmt)
archimedes_target_defaults(archimedes_checks)

add_library(archimedes_outputs STATIC outputs/atomic_file.cc outputs/result_file.cc
                                      outputs/result_layout.cc)
add_library(archimedes::outputs ALIAS archimedes_outputs)
target_link_libraries(archimedes_outputs PUBLIC archimedes::checks archimedes::inference archimedes::blocking archimedes::planning archimedes::motions archimedes::model
                                         PRIVATE hdf5::hdf5_cpp hdf5::hdf5 fmt::fmt)
archimedes_target_defaults(archimedes_outputs)

add_library(archimedes_blocking STATIC blocking/blocking_relation.cc blocking/removability.cc
                                       blocking/tool_access.cc)
add_library(archimedes::blocking ALIAS archimedes_blocking)
target_link_libraries(archimedes_blocking PUBLIC archimedes::model archimedes::kernels
                                          PRIVATE fmt::fmt opencv_imgproc)
archimedes_target_defaults(archimedes_blocking)

# Multi-move disassembly: searches over configurations of translated groups, from the geometry.
add_library(archimedes_motions STATIC motions/multi_move.cc)
add_library(archimedes::motions ALIAS archimedes_motions)
target_link_libraries(archimedes_motions PUBLIC archimedes::model PRIVATE archimedes::kernels archimedes::planning fmt::fmt)
archimedes_target_defaults(archimedes_motions)

# Declarations inferred from the geometry: over the validation's interferences and the
# removability stage's contacts.
add_library(archimedes_inference STATIC inference/fit_inference.cc)
add_library(archimedes::inference ALIAS archimedes_inference)
target_link_libraries(archimedes_inference PUBLIC archimedes::checks archimedes::blocking archimedes::model
                                           PRIVATE archimedes::kernels fmt::fmt)
archimedes_target_defaults(archimedes_inference)

# Sequence planning over the blocking relation: no geometry, no I/O.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
find_package(toml11 REQUIRED)
add_library(archimedes_planning STATIC
  planning/enumeration.cc
  planning/exact_count.cc
  planning/geometric_engine.cc
  planning/optimizer.cc
  planning/plan.cc
  planning/plan_text.cc
  planning/separation.cc
  planning/score.cc
  planning/stability.cc
  planning/sequence_planner.cc
  planning/sequence_problem.cc
)
add_library(archimedes::planning ALIAS archimedes_planning)
target_link_libraries(archimedes_planning PUBLIC archimedes::blocking archimedes::model PkgConfig::GMPXX
                                          PRIVATE fmt::fmt nlohmann_json::nlohmann_json toml11::toml11)
archimedes_target_defaults(archimedes_planning)

# Stability under gravity: the geometry the planner's stability rule reads, as plain data.
add_library(archimedes_stability STATIC stability/stability_model.cc)
add_library(archimedes::stability ALIAS archimedes_stability)
target_link_libraries(archimedes_stability PUBLIC archimedes::blocking archimedes::model archimedes::planning
                                           PRIVATE archimedes::kernels)
archimedes_target_defaults(archimedes_stability)

# From plan to robot program: the task library, the plan's state machine, V+ and JSON output.
add_library(archimedes_robot STATIC robot/grasp_finder.cc robot/program.cc robot/task_library.cc)
add_library(archimedes::robot ALIAS archimedes_robot)
target_link_libraries(archimedes_robot PUBLIC archimedes::model archimedes::kernels archimedes::planning
                                       PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
archimedes_target_defaults(archimedes_robot)
