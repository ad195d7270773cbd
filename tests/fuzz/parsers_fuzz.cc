// libFuzzer harness for the readers of text and mesh files: one binary per reader, chosen at
// compile time by ARCHIMEDES_FUZZ_READER. Bad input must end in an InputError (a message naming
// file and line); any other exception, a crash or a sanitizer report is a finding.
//
//   cmake -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DARCHIMEDES_FUZZ=ON
//   cmake --build build-fuzz --target fuzz_anf && build-fuzz/tests/fuzz/fuzz_anf -max_total_time=60
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "archimedes/core/error.h"
#include "archimedes/io/asm_file.h"
#include "archimedes/io/declaration_files.h"
#include "archimedes/io/mesh_file.h"
#include "archimedes/pipelines/batch.h"
#include "archimedes/planning/plan.h"
#include "archimedes/robot/program.h"
#include "io/step_tessellated.h"

namespace fs = std::filesystem;
using namespace archimedes;

namespace {

// The readers that take a path get the input through a file of this process's own.
fs::path WriteInput(std::string_view text, const std::string& extension) {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("archimedes-fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  const fs::path path = dir / ("input" + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(text.data(), static_cast<std::streamsize>(text.size()));
  return path;
}

void Read(std::string_view text) {
#if ARCHIMEDES_FUZZ_READER == 1
  io::ParseAnf(text, "fuzz.anf");
#elif ARCHIMEDES_FUZZ_READER == 2
  io::ParseWorkcell(text, "fuzz.workcell", Units{});
#elif ARCHIMEDES_FUZZ_READER == 3
  const auto plan = robot::ParsePlanText(std::string(text), "plan.txt");
  robot::PlanOrientations(plan, "plan.txt");
#elif ARCHIMEDES_FUZZ_READER == 4
  planning::CostWeights::Load(WriteInput(text, ".json"));
#elif ARCHIMEDES_FUZZ_READER == 5
  planning::CostWeights::Load(WriteInput(text, ".toml"));
#elif ARCHIMEDES_FUZZ_READER == 6
  io::ReadAsmTree(WriteInput(text, ".asm"));
#elif ARCHIMEDES_FUZZ_READER == 7
  robot::ReadLocations(WriteInput(text, ".locations"));
#elif ARCHIMEDES_FUZZ_READER == 8
  robot::ReadGrasps(WriteInput(text, ".grasps"));
#elif ARCHIMEDES_FUZZ_READER == 9
  pipelines::ReadManifest(WriteInput(text, ".txt"));
#elif ARCHIMEDES_FUZZ_READER == 10
  Diagnostics diagnostics;
  io::ReadMeshObjects(WriteInput(text, ".obj"), diagnostics);  // o/g objects: parts
#elif ARCHIMEDES_FUZZ_READER == 11
  Diagnostics diagnostics;
  io::ReadMeshObjects(WriteInput(text, ".stl"), diagnostics);  // solid blocks: parts
#elif ARCHIMEDES_FUZZ_READER == 12
  Diagnostics diagnostics;
  io::ReadMeshFile(WriteInput(text, ".ply"), diagnostics);
#elif ARCHIMEDES_FUZZ_READER == 13
  Diagnostics diagnostics;
  io::ReadMeshObjects(WriteInput(text, ".gltf"), diagnostics);  // a scene's mesh nodes: parts
#elif ARCHIMEDES_FUZZ_READER == 14
  Diagnostics diagnostics;
  io::ReadMeshObjects(WriteInput(text, ".off"), diagnostics);  // its header's counts
#elif ARCHIMEDES_FUZZ_READER == 15
  io::ReadTessellatedBodies(std::string(text), "fuzz.stp", 1.0);  // Part 21, AP242 tessellated
#else
#error "ARCHIMEDES_FUZZ_READER must name a reader"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    Read(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}
