#include "archimedes/io/assembly_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "archimedes/core/error.h"
#include "archimedes/core/json_input.h"
#include "archimedes/core/names.h"
#include "archimedes/io/asm_file.h"
#include "archimedes/io/declaration_files.h"
#include "archimedes/io/mesh_file.h"
#include "io/text_lines.h"

namespace archimedes::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSupported =
    "expected an .asm assembly file, a STEP file (.stp/.step), a directory of meshes, or an "
    "ASAP directory with config.json";

// A geometry file in its own frame and in run units, loaded once however often it is used.
struct SourceGeometry {
  // One for a STEP file or a mesh file of one object; a mesh file of several objects (an OBJ
  // with `o` objects, a glTF scene) has one each, every one a part of its own.
  std::vector<MeshObject> objects;
  Diagnostics diagnostics;
  double deflection = 0.0;  // run units: the largest of its STEP solids'; 0 for a mesh
};

double MillimetresToRun(const Units& units, const std::string& file, const char* what) {
  const auto mm = MillimetresPerUnit(units.name);
  if (!mm) {
    // The line that named the unit is what to change, when there is one.
    if (!units.where.file.empty()) {
      throw InputError(units.where,
                       fmt::format("'{}' is not a length unit Archimedes knows (mm, cm, m, inch, ft, "
                                   "um, ...), and the {} of {} is in millimetres",
                                   units.name, what, file));
    }
    throw InputError(file, 0, fmt::format("{} is in millimetres but the run's unit '{}' is not "
                                          "a length unit Archimedes knows (mm, cm, m, inch, ft, "
                                          "um, ...)",
                                          what, units.name));
  }
  return 1.0 / *mm;
}

SourceGeometry LoadSourceGeometry(const fs::path& file, const Units& units,
                                  const TessellationOptions& tessellation) {
  SourceGeometry geometry;
  if (IsStepFile(file)) {
    StepContent step = ReadStepFile(file, tessellation, geometry.diagnostics);
    const double factor = MillimetresToRun(units, DisplayPath(file), "STEP geometry");
    geometry.objects.resize(1);
    for (const StepLeaf& leaf : step.leaves) geometry.objects[0].mesh.Append(leaf.mesh);
    geometry.objects[0].mesh.Scale(factor);
    geometry.deflection = step.deflection_mm * factor;
  } else if (IsMeshFile(file)) {
    geometry.objects = ReadMeshObjects(file, geometry.diagnostics);
    if (units.unitless_scale != 1.0) {
      for (MeshObject& object : geometry.objects) object.mesh.Scale(units.unitless_scale);
    }
  } else {
    throw InputError(DisplayPath(file), 0,
                     fmt::format("unsupported part file format '{}' (expected a mesh such as "
                                 "STL, OBJ, PLY, glTF, or a STEP file)",
                                 file.extension().string()));
  }
  return geometry;
}

// The sibling "stem.EXT" of a file, or for a directory DIR/<name>.EXT or its only *.EXT.
std::optional<fs::path> FindCompanion(const fs::path& input, const std::string& ext) {
  if (fs::is_directory(input)) {
    const fs::path named = input / (input.filename().string() + ext);
    if (fs::exists(named)) return named;
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(input)) {
      if (entry.is_regular_file() && entry.path().extension() == ext) found.push_back(entry.path());
    }
    if (found.size() == 1) return found[0];
    if (found.size() > 1) {
      throw InputError(DisplayPath(input), 0,
                       fmt::format("{} '{}' files and none named '{}': choose one with --{}",
                                   found.size(), ext, named.filename().string(), ext.substr(1)));
    }
    return std::nullopt;
  }
  fs::path sibling = input;
  sibling.replace_extension(ext);
  if (fs::exists(sibling)) return sibling;
  return std::nullopt;
}

// Units of the run from the top-level declarations: NAME and SCALE, else the default.
Units RunUnits(const std::optional<Declarations>& top, const std::string& fallback) {
  Units units;
  units.name = fallback;
  if (top && top->units) {
    units.name = CanonicalUnitName(top->units->name);
    units.unitless_scale = top->units->scale;
    units.where = top->units->where;
  }
  return units;
}

// Factor from a nested .anf's units to the run's; InputError if they cannot be related.
double DeclarationScale(const Declarations& d, const Units& run) {
  if (!d.units) return 1.0;
  const std::string name = CanonicalUnitName(d.units->name);
  if (d.units->scale != run.unitless_scale) {
    throw InputError(d.units->where,
                     fmt::format("units scale {} differs from the run's {}: geometry files "
                                 "without units can have only one scale",
                                 d.units->scale, run.unitless_scale));
  }
  if (name == run.name) return 1.0;
  const auto from = MillimetresPerUnit(name), to = MillimetresPerUnit(run.name);
  if (!from || !to) {
    throw InputError(d.units->where, fmt::format("units '{}' cannot be converted to the run's "
                                                 "unit '{}'",
                                                 d.units->name, run.name));
  }
  return *from / *to;
}

std::vector<int> AllParts(std::size_t n) {
  std::vector<int> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<int>(i);
  return all;
}

struct Loaded {
  std::vector<Part> parts;
  std::vector<std::string> notes;  // how files of several objects were split
  std::vector<ScopedDeclarations> declarations;
  std::string file_unit;  // for STEP input
};

// Loads every distinct geometry file once, in parallel, in sorted order for determinism.
std::map<fs::path, SourceGeometry> LoadSources(const std::vector<fs::path>& files,
                                               const Units& units,
                                               const TessellationOptions& tessellation,
                                               ParallelContext& parallel) {
  std::vector<fs::path> unique(files);
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  std::vector<SourceGeometry> loaded(unique.size());
  parallel.ParallelFor(unique.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      loaded[i] = LoadSourceGeometry(unique[i], units, tessellation);
    }
  });
  std::map<fs::path, SourceGeometry> by_path;
  for (std::size_t i = 0; i < unique.size(); ++i) {
    by_path.emplace(unique[i], std::move(loaded[i]));
  }
  return by_path;
}

Part MakePart(std::string name, std::string base, const fs::path& source, const Pose& pose,
              const TriangleMesh& local_mesh, double deflection) {
  Part part;
  part.deflection = deflection;
  part.name = std::move(name);
  part.base_name = std::move(base);
  part.source = DisplayPath(source);
  part.transform = pose;
  part.mesh = local_mesh;
  part.mesh.Transform(pose);
  part.bounds = part.mesh.bounds();
  return part;
}

// The parts one placed file gives: one named `name` (base name `base`), or for a file of
// several objects one per object, named after it with `number` (object k of a file placed
// once, k itself), its base name the object's; objects without a name, or named as an
// earlier one of the file, get the file's stem or a "-2", "-3" ... after it.
void AddParts(std::vector<Part>& parts, std::vector<std::string>& notes, const std::string& name,
              const std::string& base, int number, const fs::path& source, const Pose& pose,
              const SourceGeometry& geometry) {
  if (geometry.objects.size() == 1) {
    parts.push_back(MakePart(name, base, source, pose, geometry.objects[0].mesh, geometry.deflection));
    return;
  }
  std::map<std::string, int> seen;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < geometry.objects.size(); ++k) {
    std::string object = geometry.objects[k].name.empty() ? source.stem().string() : geometry.objects[k].name;
    if (const int n = ++seen[object]; n > 1) object += fmt::format("-{}", n);
    const std::string part_name = InstanceName(object, number > 0 ? number : static_cast<int>(k) + 1);
    parts.push_back(MakePart(part_name, object, source, pose, geometry.objects[k].mesh, geometry.deflection));
    names.push_back(part_name);
  }
  std::string listed;
  for (const std::string& n : names) listed += " " + QuoteName(n);
  notes.push_back(fmt::format("{}: {} objects, one part each:{}", DisplayPath(source), names.size(), listed));
}

Loaded LoadAsm(const fs::path& input, const std::optional<Declarations>& top_anf,
               const Units& units, const TessellationOptions& tessellation,
               ParallelContext& parallel, Diagnostics& diagnostics) {
  const AsmTree tree = ReadAsmTree(input);
  if (tree.instances.empty()) throw InputError(DisplayPath(input), 0, "the assembly file lists no parts");
  std::vector<fs::path> sources;
  for (const AsmInstance& instance : tree.instances) sources.push_back(instance.source);
  Loaded loaded;
  auto geometry = LoadSources(sources, units, tessellation, parallel);
  for (auto& [path, source] : geometry) diagnostics.Merge(source.diagnostics);
  std::vector<std::vector<int>> parts_of_instance(tree.instances.size());
  for (std::size_t i = 0; i < tree.instances.size(); ++i) {
    const AsmInstance& instance = tree.instances[i];
    const std::string base = instance.source.stem().string();
    const std::size_t first = loaded.parts.size();
    AddParts(loaded.parts, loaded.notes, InstanceName(base, static_cast<int>(i) + 1), base,
             static_cast<int>(i) + 1, instance.source, instance.pose, geometry.at(instance.source));
    for (std::size_t p = first; p < loaded.parts.size(); ++p) parts_of_instance[i].push_back(static_cast<int>(p));
  }
  for (std::size_t f = 0; f < tree.files.size(); ++f) {
    std::optional<Declarations> anf;
    if (f == 0) {
      anf = top_anf;
    } else if (auto path = FindCompanion(tree.files[f], ".anf")) {
      anf = ReadAnfFile(*path);
    }
    if (!anf) continue;
    const double scale = f == 0 ? 1.0 : DeclarationScale(*anf, units);
    std::vector<int> scope;
    for (int i : tree.instances_of[f]) {
      scope.insert(scope.end(), parts_of_instance[i].begin(), parts_of_instance[i].end());
    }
    std::sort(scope.begin(), scope.end());
    loaded.declarations.push_back(ScopedDeclarations{std::move(*anf), std::move(scope), scale});
  }
  return loaded;
}

Loaded LoadStepAssembly(const fs::path& input, const std::optional<Declarations>& top_anf,
                        Units& units, const TessellationOptions& tessellation,
                        Diagnostics& diagnostics) {
  StepContent step = ReadStepFile(input, tessellation, diagnostics);
  Loaded loaded;
  loaded.file_unit = step.file_unit;
  for (const std::string& note : step.notes) loaded.notes.push_back(DisplayPath(input) + ": " + note);
  if (!(top_anf && top_anf->units)) units.name = step.file_unit;
  const double factor = MillimetresToRun(units, DisplayPath(input), "STEP geometry");
  for (std::size_t i = 0; i < step.leaves.size(); ++i) {
    StepLeaf& leaf = step.leaves[i];
    if (const auto why = WhyNotRigid(leaf.pose)) {
      throw InputError(DisplayPath(input), 0,
                       fmt::format("the placement of '{}' is not rigid: {}", leaf.path, *why));
    }
    Part part;
    part.name = InstanceName(leaf.product, static_cast<int>(i) + 1);
    part.base_name = leaf.product;
    part.source = DisplayPath(input);
    part.transform = leaf.pose;
    part.transform.topRightCorner<3, 1>() *= factor;
    part.mesh = std::move(leaf.mesh);  // already in the file (world) frame
    part.mesh.Scale(factor);
    part.bounds = part.mesh.bounds();
    part.deflection = leaf.deflection_mm * factor;
    loaded.parts.push_back(std::move(part));
  }
  if (top_anf) loaded.declarations.push_back({*top_anf, AllParts(loaded.parts.size()), 1.0});
  return loaded;
}

bool IsIgnoredInMeshDirectory(const fs::path& path) {
  const std::string name = path.filename().string();
  const std::string ext = path.extension().string();
  return name.starts_with(".") || ext == ".anf" || ext == ".workcell" || ext == ".json" ||
         ext == ".md" || ext == ".txt" || ext == ".mtl" || ext == ".puz" || ext == ".xml";
}

Loaded LoadMeshDirectory(const fs::path& input, const std::optional<Declarations>& top_anf,
                         const Units& units, const TessellationOptions& tessellation,
                         ParallelContext& parallel, Diagnostics& diagnostics) {
  std::vector<fs::path> files;
  std::map<std::string, fs::path> by_stem;
  for (const auto& entry : fs::directory_iterator(input)) {
    if (!entry.is_regular_file() || IsIgnoredInMeshDirectory(entry.path())) continue;
    if (!IsMeshFile(entry.path()) && !IsStepFile(entry.path())) {
      diagnostics.Warn("ignored-file", fmt::format("{}: not a mesh or STEP file; ignored",
                                                   DisplayPath(entry.path())));
      continue;
    }
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(DisplayPath(input), 0, fmt::format("no mesh files: {}", kSupported));
  for (const fs::path& file : files) {
    auto [it, inserted] = by_stem.emplace(file.stem().string(), file);
    if (!inserted) {
      throw InputError(DisplayPath(input), 0,
                       fmt::format("duplicate instance name '{}': both '{}' and '{}' would be "
                                   "named so",
                                   file.stem().string(), it->second.filename().string(),
                                   file.filename().string()));
    }
  }
  Loaded loaded;
  auto geometry = LoadSources(files, units, tessellation, parallel);
  for (const fs::path& file : files) {
    diagnostics.Merge(geometry.at(file).diagnostics);
    const std::string stem = file.stem().string();
    AddParts(loaded.parts, loaded.notes, stem, stem, 0, file, Pose::Identity(), geometry.at(file));
  }
  if (top_anf) loaded.declarations.push_back({*top_anf, AllParts(loaded.parts.size()), 1.0});
  return loaded;
}

Loaded LoadAsap(const fs::path& input, const std::optional<Declarations>& top_anf,
                const Units& units, const TessellationOptions& tessellation,
                ParallelContext& parallel, Diagnostics& diagnostics) {
  const fs::path config_path = input / "config.json";
  const std::string config_name = DisplayPath(config_path);
  const std::string text = ReadTextFile(config_path);
  const nlohmann::ordered_json config = ParseJsonInput<nlohmann::ordered_json>(text, config_name);
  if (!config.is_object() || config.empty()) {
    throw InputError(config_name, 0, "expected an object with one entry per part");
  }
  struct Entry {
    std::string name;
    fs::path file;
    Pose pose;
  };
  std::vector<Entry> entries;
  for (const auto& [name, value] : config.items()) {
    const auto& state = value.is_object() && value.contains("final_state") ? value["final_state"]
                                                                            : nlohmann::ordered_json();
    if (!state.is_array() || state.size() != 6 ||
        !std::all_of(state.begin(), state.end(), [](const auto& v) { return v.is_number(); })) {
      throw InputError(config_name, 0,
                       fmt::format("part '{}': final_state must be 6 numbers [x, y, z, rx, ry, rz]",
                                   name));
    }
    double s[6];
    for (int k = 0; k < 6; ++k) s[k] = state[k].template get<double>();
    if (!std::all_of(s, s + 6, [](double v) { return std::isfinite(v); })) {
      throw InputError(config_name, 0, fmt::format("part '{}': final_state is not finite", name));
    }
    const fs::path file = input / (name + ".obj");
    Pose pose = MakePose(RotationFromExtrinsicXyz(s[3], s[4], s[5]), Vec3(s[0], s[1], s[2]));
    pose.topRightCorner<3, 1>() *= units.unitless_scale;
    entries.push_back(Entry{name, file, pose});
  }
  std::vector<fs::path> files;
  for (const Entry& e : entries) {
    if (!PathExists(e.file, SourceLocation{config_name, 0})) {
      throw InputError(config_name, 0, fmt::format("part '{}' has no mesh '{}'", e.name,
                                                   DisplayPath(e.file)));
    }
    files.push_back(e.file);
  }
  Loaded loaded;
  auto geometry = LoadSources(files, units, tessellation, parallel);
  for (const Entry& e : entries) {
    diagnostics.Merge(geometry.at(e.file).diagnostics);
    AddParts(loaded.parts, loaded.notes, e.name, e.name, 0, e.file, e.pose, geometry.at(e.file));
  }
  if (top_anf) loaded.declarations.push_back({*top_anf, AllParts(loaded.parts.size()), 1.0});
  return loaded;
}

}  // namespace

std::string InstanceName(const std::string& base_name, int number) {
  return fmt::format("{}_{:02d}", base_name, number);
}

InputFormat DetectFormat(const fs::path& input) {
  std::error_code ec;
  if (!fs::exists(input, ec)) throw InputError(DisplayPath(input), 0, "no such file or directory");
  if (fs::is_directory(input)) {
    return fs::exists(input / "config.json") ? InputFormat::kAsap : InputFormat::kMeshDirectory;
  }
  if (IsAsmFile(input)) return InputFormat::kAssemblyFile;
  if (IsStepFile(input)) return InputFormat::kStep;
  if (IsMeshFile(input)) return InputFormat::kSingleMesh;
  throw InputError(DisplayPath(input), 0,
                   fmt::format("unsupported input format '{}': {}", input.extension().string(),
                               kSupported));
}

LoadResult LoadAssembly(const LoadRequest& request, ParallelContext& parallel) {
  LoadResult result;
  Assembly& assembly = result.assembly;
  assembly.input = request.input.string();
  assembly.format = DetectFormat(request.input);
  if (request.anf) RequireReadableFile(*request.anf);
  if (request.workcell) RequireReadableFile(*request.workcell);

  std::optional<Declarations> top_anf;
  if (auto path = request.anf ? request.anf : FindCompanion(request.input, ".anf")) {
    top_anf = ReadAnfFile(*path);
  }
  Units units = RunUnits(top_anf, "mm");
  Loaded loaded;
  switch (assembly.format) {
    case InputFormat::kAssemblyFile:
      loaded = LoadAsm(request.input, top_anf, units, request.tessellation, parallel,
                       result.diagnostics);
      break;
    case InputFormat::kStep:
      loaded = LoadStepAssembly(request.input, top_anf, units, request.tessellation,
                                result.diagnostics);
      break;
    case InputFormat::kMeshDirectory:
      loaded = LoadMeshDirectory(request.input, top_anf, units, request.tessellation, parallel,
                                 result.diagnostics);
      break;
    case InputFormat::kAsap:
      loaded = LoadAsap(request.input, top_anf, units, request.tessellation, parallel,
                        result.diagnostics);
      break;
    case InputFormat::kSingleMesh: {
      auto geometry = LoadSources({request.input}, units, request.tessellation, parallel);
      auto& source = geometry.begin()->second;
      result.diagnostics.Merge(source.diagnostics);
      const std::string stem = request.input.stem().string();
      AddParts(loaded.parts, loaded.notes, stem, stem, 0, request.input, Pose::Identity(), source);
      if (top_anf) loaded.declarations.push_back({*top_anf, AllParts(loaded.parts.size()), 1.0});
      break;
    }
  }
  assembly.units = units;
  result.notes = std::move(loaded.notes);
  MergePurchasedUnits(loaded.declarations, loaded.parts);
  assembly.parts = std::move(loaded.parts);
  assembly.declarations = ResolveDeclarations(loaded.declarations, assembly.parts);

  if (auto path = request.workcell ? request.workcell : FindCompanion(request.input, ".workcell")) {
    assembly.workcell = ReadWorkcellFile(*path, assembly.units);
    ResolveFixture(assembly.workcell, assembly.parts);
  }
  return result;
}

}  // namespace archimedes::io
