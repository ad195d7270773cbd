// The readers and validation, in process, on files the tests write or datasets/ generates,
// and on ../shared where present.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <regex>

#include "archimedes/checks/validate.h"
#include "archimedes/core/error.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/io/mesh_file.h"
#include "archimedes/kernels/embree_scene.h"
#include "test_support.h"

namespace archimedes {
namespace {

using testing::ScratchDir;
using testing::WriteFile;

struct Loaded {
  Assembly assembly;
  Diagnostics diagnostics;
  ValidationReport validation;
  std::vector<std::string> notes;  // the loader's (how files were split)
};

Loaded LoadAndValidate(const std::filesystem::path& input, int threads = 2) {
  ParallelContext parallel(threads);
  io::LoadRequest request;
  request.input = input;
  io::LoadResult result = io::LoadAssembly(request, parallel);
  Loaded out{std::move(result.assembly), std::move(result.diagnostics), {}, std::move(result.notes)};
  kernels::EmbreeDevice device;
  out.validation = ValidateAssembly(out.assembly, ValidationOptions{}, device, parallel, out.diagnostics);
  return out;
}

io::LoadResult Load(const std::filesystem::path& input) {
  ParallelContext parallel(2);
  io::LoadRequest request;
  request.input = input;
  return io::LoadAssembly(request, parallel);
}

std::vector<std::string> Names(const Assembly& a) {
  std::vector<std::string> names;
  for (const Part& p : a.parts) names.push_back(p.name);
  return names;
}

using testing::InputErrorOf;

void ExpectBounds(const Bounds& b, const Vec3& min, const Vec3& max, double tol = 1e-9) {
  EXPECT_TRUE(b.min.isApprox(min, tol) || (b.min - min).norm() < tol) << b.min.transpose();
  EXPECT_TRUE(b.max.isApprox(max, tol) || (b.max - max).norm() < tol) << b.max.transpose();
}

TEST(MeshFile, EveryWrittenFormatReadsBackAsTheSameClosedBox) {
  ScratchDir dir;
  const TriangleMesh box = datasets::BoxMesh(Vec3(-1, 0, 2), Vec3(3, 1, 2.5));
  for (auto format : {datasets::MeshFormat::kObj, datasets::MeshFormat::kStlAscii,
                      datasets::MeshFormat::kStlBinary, datasets::MeshFormat::kPly}) {
    const auto path = dir / (std::string("box") + std::to_string(int(format)) +
                             datasets::MeshFormatExtension(format));
    datasets::WriteMesh(box, path, format);
    ASSERT_TRUE(io::IsMeshFile(path));
    Diagnostics d;
    const TriangleMesh read = io::ReadMeshFile(path, d);
    EXPECT_EQ(read.triangles.size(), 12u) << path;
    EXPECT_EQ(read.vertices.size(), 8u) << path;  // welded
    ExpectBounds(read.bounds(), Vec3(-1, 0, 2), Vec3(3, 1, 2.5), 1e-6);
    EXPECT_TRUE(d.empty());
  }
}

TEST(MeshFile, NonFiniteAndEmptyMeshesAreErrorsWithTheLine) {
  ScratchDir dir;
  WriteFile(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
  Diagnostics d;
  EXPECT_EQ(InputErrorOf([&] { io::ReadMeshFile(dir / "nan.obj", d); }),
            (dir / "nan.obj").string() + ":3: coordinate 'nan' is not a finite number");
  WriteFile(dir / "inf.stl",
            "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
            "  vertex 0 -inf 0\n endloop\nendfacet\nendsolid x\n");
  EXPECT_EQ(InputErrorOf([&] { io::ReadMeshFile(dir / "inf.stl", d); }),
            (dir / "inf.stl").string() + ":6: coordinate '-inf' is not a finite number");
  WriteFile(dir / "empty.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_NE(InputErrorOf([&] { io::ReadMeshFile(dir / "empty.obj", d); }).find("empty.obj: "),
            std::string::npos);
  WriteFile(dir / "garbage.stl", "this is not an stl file at all\n\x01\x02");
  EXPECT_NE(InputErrorOf([&] { io::ReadMeshFile(dir / "garbage.stl", d); }).find("garbage.stl: "),
            std::string::npos);
}

// Plain OBJ files (one object of triangles) are read without Assimp, whose OBJ importer costs
// about 45 ms a file; anything else goes to Assimp. Both give the same mesh.
TEST(MeshFile, PlainObjReadsAsAssimpReadsIt) {
  ScratchDir dir;
  const std::string tetrahedron =
      "# a tetrahedron\no tet\nv 0 0 0\nv 1.1 0 0\nv 0 1.3 0\nv 0 0 0.7 1\nvn 0 0 1\nvt 0 0\ns off\n"
      "f 1 3 2\nf 1/1 2/1 4/1\nf -4//1 -1//1 -2//1\nf 2/1/1 3/1/1 4/1/1\n";
  WriteFile(dir / "plain.obj", tetrahedron);
  // plain.obj takes the plain path (PlainObj in model_test reads the same kind of file); a line
  // sends assimp.obj to Assimp.
  WriteFile(dir / "assimp.obj", tetrahedron + "l 1 2\n");
  Diagnostics d;
  const TriangleMesh plain = io::ReadMeshFile(dir / "plain.obj", d);
  EXPECT_EQ(d.CountOf("non-triangle-primitives"), 0);
  const TriangleMesh assimp = io::ReadMeshFile(dir / "assimp.obj", d);
  EXPECT_EQ(d.CountOf("non-triangle-primitives"), 1);
  EXPECT_EQ(plain.triangles.size(), 4u);
  EXPECT_EQ(plain.vertices, assimp.vertices);
  EXPECT_EQ(plain.triangles, assimp.triangles);
  EXPECT_EQ(plain.vertices[1], Vec3(0, static_cast<float>(1.3), 0));  // float, as Assimp reads
  // An index out of range goes to Assimp too, whose error names the file.
  WriteFile(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_NE(InputErrorOf([&] { io::ReadMeshFile(dir / "bad.obj", d); }).find("bad.obj"), std::string::npos);
}

TEST(MeshFile, PolygonsAreTriangulated) {
  ScratchDir dir;
  WriteFile(dir / "quads.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  Diagnostics d;
  const TriangleMesh cube = io::ReadMeshFile(dir / "quads.obj", d);
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_EQ(cube.triangles.size(), 12u);
}

// Found by fuzzing: Assimp loops without end on a PLY header it cannot finish (the header is
// checked first), and passes faces as written (they are checked before use).
// Found by fuzzing: Assimp reads past its arrays on a face naming a vertex the file lacks, and
// takes any first line's numbers as counts.
TEST(MeshFile, BrokenOffFilesAreErrorsWithTheLine) {
  ScratchDir dir;
  Diagnostics d;
  const auto error_of = [&](const std::string& text) {
    WriteFile(dir / "m.off", text);
    return InputErrorOf([&] { io::ReadMeshObjects(dir / "m.off", d); });
  };
  const std::string vertices = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(error_of(vertices + "3 0 1 24\n"), (dir / "m.off").string() + ":6: OFF face 0 names vertex '24' of 3");
  EXPECT_EQ(error_of(vertices + "2 0 1\n"),
            (dir / "m.off").string() + ":6: OFF face 0 is not a count of three or more vertices and their indices");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), (dir / "m.off").string() + ":4: OFF vertex 1 is not three numbers");
  EXPECT_EQ(error_of("OFF3\n 11111111111111111 0.2\n"),
            (dir / "m.off").string() + ":1: 'OFF3' is not an OFF header (OFF, COFF, NOFF, STOFF, 4OFF, ...)");
  WriteFile(dir / "m.off", vertices + "3 0 1 2\n");
  EXPECT_EQ(io::ReadMeshObjects(dir / "m.off", d).at(0).mesh.triangles.size(), 1u);
}

TEST(MeshFile, BrokenPlyFilesAreErrorsWithTheLine) {
  ScratchDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto error_of = [&](const std::string& text) {
    WriteFile(dir / "m.ply", text);
    Diagnostics d;
    return InputErrorOf([&] { io::ReadMeshFile(dir / "m.ply", d); });
  };
  const std::string m = (dir / "m.ply").string();
  EXPECT_EQ(error_of(header + "property list uchar int vertex_inddoublend_header\n" + body),
            m + ":9: not a PLY header line ('0 0 0'): the header ends at end_header");
  EXPECT_EQ(error_of(header + "property list uchar int vertex_indices\n"),
            m + ":8: the PLY header has no end_header line");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 40000000000\n"),
            m + ":3: PLY element 'vertex' has count 40000000000: more than this file of 48 bytes can hold");
  EXPECT_EQ(error_of("solid\n"), m + ":1: not a PLY file: the first line is not 'ply'");
  // Junk after "ply" (Assimp's reader corrupted its heap on it).
  EXPECT_EQ(error_of("ply lhar\n" + header.substr(4)), m + ":1: not a PLY file: the first line is not 'ply'");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nproperty float x\n"),
            m + ":3: not a PLY header line ('property float x'): a property before any element");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty flaot x\n"),
            m + ":4: not a PLY header line ('property flaot x'): expected 'property TYPE NAME' or "
                "'property list INTEGER_TYPE TYPE NAME'");
  // Bodies that do not hold what the header declares (Assimp allocated gigabytes on one).
  const std::string full = header + "property list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(error_of(full + "0 0 0\n1 0 0\n"), m + ":11: the file ends inside element 'vertex' 2 of 3 (the header "
                                                  "declares more)");
  EXPECT_EQ(error_of(full + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), m + ":11: coordinate 'nan' is not a finite number");
  EXPECT_EQ(error_of(full + "0 0 0\n1 0 0\n0 1 0x\n3 0 1 2\n"),
            m + ":12: '0x' is not a number (property 'z' of element 'vertex' 2)");
  EXPECT_EQ(error_of(full + "0 0 0\n1 0 0\n0 1 0\n4000 0 1 2\n"),
            m + ":13: list count 4000 of property 'vertex_indices' of element 'face' 0 is not a count this file "
                "can hold");
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n";
  binary += std::string(36, '\0') + std::string(1, '\x03') + std::string(8, '\0');  // 12 bytes of indices declared
  EXPECT_EQ(error_of(binary), m + ": the file ends inside element 'face' 0 of 1 (the header declares more)");
  // The same binary file, whole, reads (this machine is little-endian, as the file says).
  binary.resize(binary.size() - 45);
  for (const float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) binary.append(reinterpret_cast<const char*>(&c), 4);
  binary += '\x03';
  for (const std::int32_t i : {0, 1, 2}) binary.append(reinterpret_cast<const char*>(&i), 4);
  WriteFile(dir / "binary.ply", binary);
  Diagnostics binary_diagnostics;
  EXPECT_EQ(io::ReadMeshFile(dir / "binary.ply", binary_diagnostics).triangles.size(), 1u);
  // A face naming a vertex the file does not have (it reached the welding past the vertices).
  EXPECT_EQ(error_of(header + "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 3 1\n"),
            m + ": face 0 refers to vertex 3, but the mesh has 3 vertices");
  // A face with no vertices among triangles (it made Assimp's triangulation abort the process).
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                     "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                     "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n"),
            m + ": face 1 has no vertices");
  // The same header, finished, reads (with Windows line ends too).
  WriteFile(dir / "ok.ply", header + "property list uchar int vertex_indices\nend_header\n" + body);
  Diagnostics d;
  EXPECT_EQ(io::ReadMeshFile(dir / "ok.ply", d).triangles.size(), 1u);
  std::string crlf = header + "property list uchar int vertex_indices\nend_header\n" + body;
  for (std::size_t at = crlf.find('\n'); at != std::string::npos; at = crlf.find('\n', at + 2)) crlf.insert(at, "\r");
  WriteFile(dir / "crlf.ply", crlf);
  EXPECT_EQ(io::ReadMeshFile(dir / "crlf.ply", d).triangles.size(), 1u);
}

TEST(AsmFile, RecursiveSubassembliesComposePosesAndNumberInstancesInFileOrder) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "cube.stl",
                      datasets::MeshFormat::kStlAscii);
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3(2, 1, 1)), dir / "parts" / "bar.obj",
                      datasets::MeshFormat::kObj);
  // sub.asm: a bar at the origin and a cube on top of it; placed twice, once turned 90 degrees
  // about z and shifted.
  WriteFile(dir / "parts" / "sub.asm",
            "bar.obj 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"
            "../cube.stl 1 0 0 0  0 1 0 0  0 0 1 1  0 0 0 1  # on top\n");
  WriteFile(dir / "top.asm",
            "# two subassemblies and a loose cube\n"
            "parts/sub.asm 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"
            "cube.stl      1 0 0 5  0 1 0 0  0 0 1 0  0 0 0 1\n"
            "parts/sub.asm 0 -1 0 10  1 0 0 0  0 0 1 0  0 0 0 1\n");
  WriteFile(dir / "parts" / "sub.anf", "pressfit cube bar 0 0 -1\n");
  const Loaded l = LoadAndValidate(dir / "top.asm");
  EXPECT_EQ(Names(l.assembly),
            (std::vector<std::string>{"bar_01", "cube_02", "cube_03", "bar_04", "cube_05"}));
  EXPECT_EQ(l.assembly.units.name, "mm");
  const auto& p = l.assembly.parts;
  ExpectBounds(p[0].bounds, Vec3(0, 0, 0), Vec3(2, 1, 1));
  ExpectBounds(p[1].bounds, Vec3(0, 0, 1), Vec3(1, 1, 2));
  ExpectBounds(p[2].bounds, Vec3(5, 0, 0), Vec3(6, 1, 1));
  // Rotated 90 degrees about z: the bar's x extent [0, 2] becomes y [0, 2]; x = 10 - y.
  ExpectBounds(p[3].bounds, Vec3(9, 0, 0), Vec3(10, 2, 1));
  ExpectBounds(p[4].bounds, Vec3(9, 0, 1), Vec3(10, 1, 2));
  EXPECT_EQ(p[3].base_name, "bar");
  EXPECT_NE(p[3].source.find("bar.obj"), std::string::npos);
  // The nested .anf's bare names cover the instances of its own file only, once per include.
  ASSERT_EQ(l.assembly.declarations.fits.size(), 2u);
  EXPECT_TRUE(l.assembly.declarations.HasFit(0, 1));
  EXPECT_TRUE(l.assembly.declarations.HasFit(3, 4));
  EXPECT_FALSE(l.assembly.declarations.HasFit(2, 0));
}

TEST(AsmFile, BadLinesAreErrorsWithFileAndLine) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "cube.stl",
                      datasets::MeshFormat::kStlAscii);
  const auto error_for = [&](const std::string& text) {
    WriteFile(dir / "a.asm", text);
    ParallelContext parallel(1);
    return InputErrorOf([&] { io::LoadRequest request;
      request.input = dir / "a.asm";
      io::LoadAssembly(request, parallel); });
  };
  const std::string a = (dir / "a.asm").string();
  EXPECT_EQ(error_for("\ncube.stl 1 0 0 0 0 1 0 0 0 0 1 0\n"),
            a + ":2: expected a file name and 16 pose numbers (a row-major 4x4 matrix), found 13 "
                "fields");
  EXPECT_EQ(error_for("cube.stl 2 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n").substr(0, a.size() + 39),
            a + ":1: the pose of 'cube.stl' is not rigid");
  EXPECT_EQ(error_for("cube.stl 1 0 0 inf  0 1 0 0  0 0 1 0  0 0 0 1\n"),
            a + ":1: pose entry m03 is inf: not finite");
  EXPECT_EQ(error_for("missing.stl 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"),
            a + ":1: no such file '" + (dir / "missing.stl").string() + "'");
  EXPECT_EQ(error_for("a.asm 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"),
            a + ":1: '" + a + "' includes itself (a cycle of subassemblies)");
  EXPECT_EQ(error_for("cube.stl 1 0 0 x  0 1 0 0  0 0 1 0  0 0 0 1\n"),
            a + ":1: pose entry m03 'x' is not a number");
  // A name the system cannot look up (longer than a file name may be; found by fuzzing, it
  // escaped as a std::filesystem error): an input error at the line, for parts and for .asm.
  const std::string long_name(300, 'x');
  for (const std::string& name : {long_name + ".stl", long_name + ".asm"}) {
    EXPECT_EQ(error_for("\n" + name + " 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"),
              a + ":2: cannot look up '" + (dir / name).string() + "': File name too long");
  }
}

TEST(MeshDirectory, PartsAreNamedByStemInSortedOrder) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 2)), dir / "b_top.ply",
                      datasets::MeshFormat::kPly);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), dir / "a_base.stl",
                      datasets::MeshFormat::kStlBinary);
  WriteFile(dir / "notes.md", "not geometry\n");
  const Loaded l = LoadAndValidate(dir.path());
  EXPECT_EQ(l.assembly.format, InputFormat::kMeshDirectory);
  EXPECT_EQ(Names(l.assembly), (std::vector<std::string>{"a_base", "b_top"}));
  ExpectBounds(l.assembly.parts[1].bounds, Vec3(0, 0, 1), Vec3(1, 1, 2), 1e-6);
  EXPECT_TRUE(l.validation.interpenetrations.empty());  // stacked, touching
}

// --- files of several objects --------------------------------------------------------

std::string ObjObjects(const std::vector<std::pair<std::string, TriangleMesh>>& objects) {
  std::string text;
  std::size_t base = 1;
  for (const auto& [name, mesh] : objects) {
    text += (name.empty() ? std::string("g") : "o " + name) + "\n";
    for (const Vec3& v : mesh.vertices) text += fmt::format("v {:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
    for (const Triangle& t : mesh.triangles) {
      text += fmt::format("f {} {} {}\n", base + t[0], base + t[1], base + t[2]);
    }
    base += mesh.vertices.size();
  }
  return text;
}

std::string StlSolids(const std::vector<std::pair<std::string, TriangleMesh>>& objects) {
  std::string text;
  for (const auto& [name, mesh] : objects) {
    text += "solid " + name + "\n";
    for (const Triangle& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const Vec3 n = (b - a).cross(c - a).normalized();
      text += fmt::format("facet normal {} {} {}\nouter loop\n", n.x(), n.y(), n.z());
      for (const Vec3* v : {&a, &b, &c}) text += fmt::format("vertex {:.9g} {:.9g} {:.9g}\n", v->x(), v->y(), v->z());
      text += "endloop\nendfacet\n";
    }
    text += "endsolid " + name + "\n";
  }
  return text;
}

// The Owl puzzle's three pieces as one OBJ of three objects, and as one ASCII STL of three
// solids: three parts named after their objects (interlocked: no plan), as from three files.
TEST(MultiObject, ThePuzzleInOneFileIsItsThreePieces) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const std::filesystem::path owl = shared / "puzzles" / "fig_13_results_smooth" / "Owl_5x5x5_K3_L7";
  Diagnostics d;
  std::vector<std::pair<std::string, TriangleMesh>> pieces;
  for (int k = 1; k <= 3; ++k) {
    pieces.emplace_back(fmt::format("piece{}", k), io::ReadMeshFile(owl / fmt::format("piece{}.obj", k), d));
  }
  WriteFile(dir / "owl.obj", ObjObjects(pieces));
  WriteFile(dir / "owl_solids.stl", StlSolids(pieces));
  const Loaded separate = LoadAndValidate(owl);
  for (const char* file : {"owl.obj", "owl_solids.stl"}) {
    SCOPED_TRACE(file);
    const Loaded one = LoadAndValidate(dir / file);
    EXPECT_EQ(one.assembly.format, InputFormat::kSingleMesh);
    EXPECT_EQ(Names(one.assembly), (std::vector<std::string>{"piece1_01", "piece2_02", "piece3_03"}));
    EXPECT_EQ(one.assembly.parts[1].base_name, "piece2");
    ASSERT_EQ(separate.assembly.parts.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(one.assembly.parts[k].mesh.triangles.size(), separate.assembly.parts[k].mesh.triangles.size());
      ExpectBounds(one.assembly.parts[k].bounds, separate.assembly.parts[k].bounds.min,
                   separate.assembly.parts[k].bounds.max, 1e-5);
    }
  }
  const testing::CommandResult r = testing::RunCli({"plan", (dir / "owl.obj").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  parts      3 ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  split      " + (dir / "owl.obj").string() +
                          ": 3 objects, one part each: piece1_01 piece2_02 piece3_03"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("sequences  NOT feasible"), std::string::npos) << r.output;
}

// A glTF scene: a grouping node moved by (10, 0, 0) holding two cube nodes (their own
// translations composed with it), and a node whose mesh has two primitives (one part); names
// are the nodes'. Placed twice by an .asm, each placement numbers its parts, and the .anf of
// the scene's file scopes to them.
TEST(MultiObject, GltfNodesArePartsWithComposedTransforms) {
  ScratchDir dir;
  const TriangleMesh cube = datasets::BoxMesh(Vec3::Zero(), Vec3::Ones());
  datasets::WriteGltfScene(
      {{"frame", Vec3(10, 0, 0), {}, {1, 2}},
       {"left block", Vec3(0, 0, 0), {cube}, {}},
       {"right block", Vec3(1, 0, 0), {cube}, {}},
       {"stand", Vec3(10, 0, -1), {datasets::BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                                   datasets::BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1))}, {}}},
      dir / "scene.gltf");
  const Loaded l = LoadAndValidate(dir / "scene.gltf");
  ASSERT_EQ(Names(l.assembly), (std::vector<std::string>{"left block_01", "right block_02", "stand_03"}));
  ExpectBounds(l.assembly.parts[0].bounds, Vec3(10, 0, 0), Vec3(11, 1, 1), 1e-6);
  ExpectBounds(l.assembly.parts[1].bounds, Vec3(11, 0, 0), Vec3(12, 1, 1), 1e-6);
  ExpectBounds(l.assembly.parts[2].bounds, Vec3(10, 0, -1), Vec3(12, 1, 0), 1e-6);
  EXPECT_EQ(l.assembly.parts[2].mesh.triangles.size(), 24u);

  WriteFile(dir / "twice.asm", "scene.gltf  1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"
                               "scene.gltf  1 0 0 0  0 1 0 0  0 0 1 5  0 0 0 1\n");
  WriteFile(dir / "twice.anf", "gripper vacuum stand\n");
  const Loaded placed = LoadAndValidate(dir / "twice.asm");
  EXPECT_EQ(Names(placed.assembly), (std::vector<std::string>{"left block_01", "right block_01", "stand_01",
                                                               "left block_02", "right block_02", "stand_02"}));
  ExpectBounds(placed.assembly.parts[5].bounds, Vec3(10, 0, 4), Vec3(12, 1, 5), 1e-6);
  EXPECT_EQ(placed.assembly.declarations.gripper_of_part,
            (std::vector<std::string>{"", "", "vacuum", "", "", "vacuum"}));
}

// Debian's assimp-testmodels (scripts/setup installs it): the two-cylinder engine's 67 mesh
// nodes are 67 parts, and the run gives a real result (here a proof, with its witnesses).
TEST(MultiObject, TheTwoCylinderEngineIsSixtySevenParts) {
  const std::filesystem::path engine =
      "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  if (!std::filesystem::exists(engine)) GTEST_SKIP() << engine << " is absent (apt-get install assimp-testmodels)";
  ScratchDir dir;
  const testing::CommandResult r = testing::RunCli({"plan", engine.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  parts      67 (110336 triangles)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": 67 objects, one part each: "), std::string::npos) << r.output;
  EXPECT_EQ(testing::ReadStrings(dir / "out" / "result.h5", "/parts/name").size(), 67u);
  // A plan, or the proof that none exists: never an error.
  EXPECT_TRUE(r.output.find("  best plan  ") != std::string::npos ||
              r.output.find("  proof      no assembly plan exists") != std::string::npos)
      << r.output;
}

// A STEP product whose shape is three solids is three parts, named after the product and
// numbered, with a note that says so.
TEST(MultiObject, AStepProductOfThreeSolidsIsThreeParts) {
  ScratchDir dir;
  const auto g = datasets::GenerateMultiBodyProduct(dir.path());
  const io::LoadResult loaded = Load(g.entry);
  EXPECT_EQ(Names(loaded.assembly), (std::vector<std::string>{"base plate_01", "bars_02", "bars_03", "bars_04"}));
  for (int k = 0; k < 3; ++k) {
    ExpectBounds(loaded.assembly.parts[1 + k].bounds, Vec3(10 + 30 * k, 10, 10), Vec3(30 + 30 * k, 30, 20), 1e-6);
    EXPECT_EQ(loaded.assembly.parts[1 + k].base_name, "bars");
  }
  ASSERT_EQ(loaded.notes.size(), 1u);
  EXPECT_NE(loaded.notes[0].find("multi body.stp: product 'bars' holds 3 solids: one part each"), std::string::npos)
      << loaded.notes[0];
}

// AP242 tessellated geometry only (OpenCASCADE 7.6 reads none of it): the product structure's
// nested placements (one turned), the file's inches, faces with and without point index lists and
// of strips and fans, all closed and consistently oriented outwards.
TEST(TessellatedStep, ProductStructurePlacementsAndInches) {
  ScratchDir dir;
  const auto g = datasets::GenerateTessellatedStep(dir.path());
  const Loaded loaded = LoadAndValidate(g.entry);
  EXPECT_EQ(Names(loaded.assembly), g.part_names);
  EXPECT_EQ(loaded.assembly.units.name, "inch");
  const double in = 1 / 25.4;
  ExpectBounds(loaded.assembly.parts[0].bounds, Vec3(0, 0, 0), Vec3(60, 20, 20) * in, 1e-9);
  ExpectBounds(loaded.assembly.parts[1].bounds, Vec3(10, 5, 10) * in, Vec3(20, 15, 25) * in, 1e-9);
  ExpectBounds(loaded.assembly.parts[2].bounds, Vec3(40, 5, 10) * in, Vec3(50, 15, 25) * in, 1e-9);
  ExpectBounds(loaded.assembly.parts[3].bounds, Vec3(5, 0, 25) * in, Vec3(55, 20, 30) * in, 1e-9);
  EXPECT_EQ(loaded.assembly.parts[1].base_name, "peg");
  ASSERT_EQ(loaded.notes.size(), 1u);
  EXPECT_NE(loaded.notes[0].find("pegged_block.stp: 4 parts from AP242 tessellated geometry"), std::string::npos)
      << loaded.notes[0];
  // The B-rep twin meshes to the same triangle counts; every tessellated part is closed and
  // encloses a positive volume (its triangles wind outwards).
  const Loaded brep = LoadAndValidate(dir / "brep" / "pegged_block.stp");
  for (std::size_t i = 0; i < 4; ++i) {
    const TriangleMesh& mesh = loaded.assembly.parts[i].mesh;
    EXPECT_EQ(mesh.triangles.size(), brep.assembly.parts[i].mesh.triangles.size()) << i;
    double volume = 0;
    for (const Triangle& t : mesh.triangles) {
      volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6;
    }
    EXPECT_GT(volume, 0) << i;
  }
  for (const Warning& w : loaded.diagnostics.warnings()) ADD_FAILURE() << w.message;
}

// The same solids as tessellated inches and as B-rep millimetres give the same relation, and
// each peg leaves its pocket along +z only.
TEST(TessellatedStep, BlockingEqualsTheBrepTwins) {
  ScratchDir dir;
  const auto g = datasets::GenerateTessellatedStep(dir.path());
  const auto tessellated = testing::RunCli({"plan", g.entry.string(), "--out", (dir / "t").string()});
  ASSERT_EQ(tessellated.exit_code, 0) << tessellated.output;
  const auto brep = testing::RunCli({"plan", (dir / "brep" / "pegged_block.stp").string(), "--out", (dir / "b").string()});
  ASSERT_EQ(brep.exit_code, 0) << brep.output;
  std::vector<unsigned long long> shape;
  const std::vector<double> blocking = testing::ReadDoubles(dir / "t" / "result.h5", "/blocking", &shape);
  EXPECT_EQ(blocking, testing::ReadDoubles(dir / "b" / "result.h5", "/blocking"));
  const std::vector<double> directions = testing::ReadDoubles(dir / "t" / "result.h5", "/directions");
  ASSERT_EQ(shape.size(), 3u);
  ASSERT_EQ(shape[1], 4u);
  for (unsigned long long d = 0; d < shape[0]; ++d) {
    const bool up = directions[3 * d + 2] == 1.0;
    for (int peg : {1, 2}) {
      EXPECT_EQ(blocking[(d * 4 + peg) * 4 + 0] != 0, !up) << "direction " << d << " peg " << peg;
    }
  }
}

// A tessellated shape no product refers to is a part of its own. Its faces are strips that start
// the other way round than OpenCASCADE reads them: the faces' normals decide, and the cube
// encloses a positive volume.
TEST(TessellatedStep, StripsFollowTheFacesNormalsAndAShapeWithoutProductIsAPart) {
  ScratchDir dir;
  std::string data = "#1=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n"
                     "#2=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#1))"
                     "REPRESENTATION_CONTEXT('',''));\n#3=COORDINATES_LIST('',8,(";
  for (int k = 0; k < 8; ++k) data += fmt::format("{}({}.,{}.,{}.)", k ? "," : "", k & 1, (k >> 1) & 1, (k >> 2) & 1);
  data += "));\n";
  // Each face's corners counter-clockwise from outside (corner index 1 + x + 2y + 4z), written as
  // the strip (p1, p2, p4, p3) whose first triangle is (p1, p2, p4).
  const int faces[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  const char* normals[6] = {"(0.,0.,-1.)", "(0.,0.,1.)", "(0.,-1.,0.)", "(0.,1.,0.)", "(-1.,0.,0.)", "(1.,0.,0.)"};
  std::string refs;
  for (int f = 0; f < 6; ++f) {
    data += fmt::format("#{}=COMPLEX_TRIANGULATED_FACE('',#3,8,({}),$,(),(({},{},{},{})),());\n", 10 + f, normals[f],
                        faces[f][0], faces[f][1], faces[f][3], faces[f][2]);
    refs += fmt::format("{}#{}", f ? "," : "", 10 + f);
  }
  data += "#20=TESSELLATED_SOLID('',(" + refs + "),$);\n#21=TESSELLATED_SHAPE_REPRESENTATION('cube',(#20),#2);\n";
  WriteFile(dir / "cube.stp", "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\n"
                              "FILE_SCHEMA(('AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF'));\nENDSEC;\nDATA;\n" +
                                  data + "ENDSEC;\nEND-ISO-10303-21;\n");
  const Loaded l = LoadAndValidate(dir / "cube.stp");
  ASSERT_EQ(Names(l.assembly), (std::vector<std::string>{"cube_01"}));
  const TriangleMesh& mesh = l.assembly.parts[0].mesh;
  EXPECT_EQ(mesh.triangles.size(), 12u);
  double volume = 0;
  for (const Triangle& t : mesh.triangles) {
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6;
  }
  EXPECT_NEAR(volume, 1.0, 1e-12);
  for (const Warning& w : l.diagnostics.warnings()) ADD_FAILURE() << w.message;
}

// Damage in the tessellated entities is an error at the entity's line.
TEST(TessellatedStep, AnIndexPastItsPointsIsAnErrorAtTheLine) {
  ScratchDir dir;
  const auto g = datasets::GenerateTessellatedStep(dir.path());
  std::string text = testing::ReadFile(g.entry);
  const std::size_t face = text.find("=TRIANGULATED_FACE(");
  ASSERT_NE(face, std::string::npos);
  const std::size_t first_index = text.rfind(",((", text.find(";", face)) + 3;
  text.replace(first_index, text.find(',', first_index) - first_index, "999");
  WriteFile(g.entry, text);
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + face, '\n')) + 1;
  const std::string error = InputErrorOf([&] { LoadAndValidate(g.entry); });
  EXPECT_NE(error.find(fmt::format("pegged_block.stp:{}: STEP entity #", line)), std::string::npos) << error;
  EXPECT_NE(error.find("(TRIANGULATED_FACE): a triangle refers to point 999 of "), std::string::npos) << error;
}

// A product whose shape representation holds no solid (a skeleton product, or a shape the file
// lost) is not a part, and a warning names it; a tessellated body fills a product whose B-rep is
// empty.
TEST(StepAssembly, ProductsWithoutSolidsAreWarnedAndLeftOut) {
  ScratchDir dir;
  datasets::GenerateTessellatedStep(dir.path());
  std::string text = testing::ReadFile(dir / "brep" / "pegged_block.stp");
  const std::size_t last = text.rfind("ADVANCED_BREP_SHAPE_REPRESENTATION(");  // the bar's
  ASSERT_NE(last, std::string::npos);
  const std::size_t end = text.find(';', last);
  std::smatch m;
  const std::string entity = text.substr(last, end - last);
  ASSERT_TRUE(std::regex_match(entity, m, std::regex(R"(ADVANCED_BREP_SHAPE_REPRESENTATION\('',\((#\d+),#\d+\),(#\d+)\))")))
      << entity;
  text.replace(last, end - last, "SHAPE_REPRESENTATION('',(" + m[1].str() + ")," + m[2].str() + ")");
  WriteFile(dir / "no bar.stp", text);
  const Loaded l = LoadAndValidate(dir / "no bar.stp");
  EXPECT_EQ(Names(l.assembly), (std::vector<std::string>{"block_01", "peg_02", "peg_03"}));
  EXPECT_EQ(l.diagnostics.CountOf("missing-shape"), 1);
  ASSERT_FALSE(l.diagnostics.warnings().empty());
  EXPECT_NE(l.diagnostics.warnings()[0].message.find("no bar.stp: 1 product occurrence has no solid and is not a part: 'bar'"),
            std::string::npos)
      << l.diagnostics.warnings()[0].message;
}

TEST(MeshDirectory, DuplicateStemsAreAnError) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "a.stl",
                      datasets::MeshFormat::kStlAscii);
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "a.obj",
                      datasets::MeshFormat::kObj);
  EXPECT_NE(InputErrorOf([&] { LoadAndValidate(dir.path()); }).find("duplicate instance name 'a'"),
            std::string::npos);
}

TEST(AsapLayout, FinalStatePlacesLocalMeshesWithExtrinsicXyzEuler) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 0), Vec3(2, 1, 1)), dir / "0.obj",
                      datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 0), Vec3(2, 1, 1)), dir / "7.obj",
                      datasets::MeshFormat::kObj);
  const double q = std::numbers::pi / 2;
  WriteFile(dir / "config.json",
            "{\n \"7\": {\"initial_state\": [0,0,0,0,0,0], \"final_state\": [0, 0, 0, 0, 0, 0]},\n"
            " \"0\": {\"final_state\": [10, 0, 0, " + std::to_string(q) + ", 0, " +
                std::to_string(q) + "]}\n}\n");
  const Loaded l = LoadAndValidate(dir.path());
  EXPECT_EQ(l.assembly.format, InputFormat::kAsap);
  EXPECT_EQ(Names(l.assembly), (std::vector<std::string>{"7", "0"}));  // file order
  // Rz(90) Rx(90): x -> y, y -> z, z -> x. The box [0,2]x[0,1]x[0,1] becomes
  // x [0,1], y [0,2], z [0,1], then shifted by 10 in x.
  ExpectBounds(l.assembly.parts[1].bounds, Vec3(10, 0, 0), Vec3(11, 2, 1), 1e-5);
}

TEST(AsapLayout, MalformedConfigIsAnErrorWithTheLine) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "0.obj",
                      datasets::MeshFormat::kObj);
  WriteFile(dir / "config.json", "{\n \"0\": {\"final_state\": [1, 2, 3]}\n}\n");
  EXPECT_NE(InputErrorOf([&] { LoadAndValidate(dir.path()); })
                .find("part '0': final_state must be 6 numbers"),
            std::string::npos);
  WriteFile(dir / "config.json", "{\n \"0\": {\"final_state\": [1, 2, 3,\n}\n");
  EXPECT_NE(InputErrorOf([&] { LoadAndValidate(dir.path()); }).find("config.json:3: not valid JSON"),
            std::string::npos);
  WriteFile(dir / "config.json", "{\"1\": {\"final_state\": [0, 0, 0, 0, 0, 0]}}");
  EXPECT_NE(InputErrorOf([&] { LoadAndValidate(dir.path()); }).find("part '1' has no mesh"),
            std::string::npos);
}

TEST(PatternWheel, LoadsThirteenNamedStepPartsInInchesWithTheSeedDeclarations) {
  ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir.path());
  const Loaded l = LoadAndValidate(generated.entry);
  EXPECT_EQ(Names(l.assembly), generated.part_names);
  EXPECT_EQ(l.assembly.units.name, "inch");
  EXPECT_GT(l.assembly.tessellation_tolerance(), 0);
  const Assembly& a = l.assembly;
  // The wheels' teeth reach 0.46 / 0.465 in; the shaft runs from z = -0.2 to 0.309.
  ExpectBounds(a.parts[a.FindPart("shaft_13")].bounds, Vec3(-0.0625, -0.0625, -0.2),
               Vec3(0.0625, 0.0625, 0.309), 1e-3);
  const Bounds a2 = a.parts[a.FindPart("a2_01")].bounds;
  EXPECT_NEAR(a2.max.x(), 0.46, 2e-3);
  EXPECT_NEAR(a2.min.z(), 0.0, 1e-6);
  EXPECT_NEAR(a2.max.z(), 0.05, 1e-6);
  const Bounds pin = a.parts[a.FindPart("alpin_02")].bounds;
  EXPECT_NEAR(0.5 * (pin.min.x() + pin.max.x()), 0.305, 1e-4);
  // Figure 2: six bare-name press fits expand to ten pairs; 15 weld sites plus the gear ring.
  EXPECT_EQ(a.declarations.fits.size(), 10u);
  EXPECT_EQ(a.declarations.tools.size(), 16u);
  ASSERT_EQ(a.declarations.subassemblies.size(), 1u);
  EXPECT_EQ(a.declarations.subassemblies[0].parts.size(), 7u);
  EXPECT_EQ(a.declarations.gripper_of_part[a.FindPart("a3_07")], "vacuum");
  EXPECT_EQ(a.declarations.gripper_of_part[a.FindPart("spacer_09")], "parallel_jaw");
  EXPECT_EQ(a.workcell.Grippers(), (std::vector<std::string>{"parallel_jaw", "bgripper", "vacuum"}));
  EXPECT_NEAR(*a.workcell.Find("parallel_jaw", "grip_maximum")->length, 7.1 / 2.54, 1e-9);
  // The press fits are modelled as 0.002 in of interference, and declared: no warning.
  EXPECT_TRUE(l.validation.interpenetrations.empty());
  EXPECT_EQ(l.diagnostics.CountOf("open-mesh"), 0);
  EXPECT_EQ(l.diagnostics.CountOf("non-manifold-mesh"), 0);
  EXPECT_LT(l.validation.contact_tolerance, 0.002);
}

TEST(PatternWheel, WithoutTheFiguresDeclarationsTheTenPressFitsAreListed) {
  ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir.path());
  std::filesystem::remove(dir / "wheels.anf");
  const Loaded l = LoadAndValidate(generated.entry);
  ASSERT_EQ(l.validation.interpenetrations.size(), 10u);
  for (const Interpenetration& i : l.validation.interpenetrations) {
    const std::string a = l.assembly.parts[i.part_a].base_name, b = l.assembly.parts[i.part_b].base_name;
    EXPECT_TRUE(a == "a2" || b == "a3") << a << " " << b;
    EXPECT_NEAR(i.max_depth, 0.002, 0.0005);  // the modelled interference
  }
  EXPECT_EQ(l.diagnostics.CountOf("interpenetration"), 10);
}

TEST(StepAssembly, ProductStructureNamesPlacementsAndTheFilesUnit) {
  ScratchDir dir;
  const auto generated = datasets::GenerateStepAssembly(dir.path());
  const Loaded l = LoadAndValidate(generated.entry);
  const Assembly& a = l.assembly;
  EXPECT_EQ(a.format, InputFormat::kStep);
  EXPECT_EQ(Names(a), generated.part_names);
  EXPECT_EQ(a.units.name, "m");  // the file's own unit
  ExpectBounds(a.parts[0].bounds, Vec3(0, 0, 0), Vec3(0.2, 0.1, 0.01), 1e-9);
  // Pins: radius 5 mm, 40 mm long from z = -10 mm; the first pair at (50, 50), the second at
  // (150, 20) turned 90 degrees, so its second pin (local x = 30) lands at (150, 50).
  const double r = 0.005, tess = a.tessellation_tolerance();
  const Vec3 centres[4] = {{0.05, 0.05, 0}, {0.08, 0.05, 0}, {0.15, 0.02, 0}, {0.15, 0.05, 0}};
  for (int i = 0; i < 4; ++i) {
    const Bounds b = a.parts[1 + i].bounds;
    EXPECT_NEAR(b.min.z(), -0.01, 1e-9);
    EXPECT_NEAR(b.max.z(), 0.03, 1e-9);
    EXPECT_NEAR(0.5 * (b.min.x() + b.max.x()), centres[i].x(), tess + 1e-9) << i;
    EXPECT_NEAR(0.5 * (b.min.y() + b.max.y()), centres[i].y(), tess + 1e-9) << i;
    EXPECT_LE(b.max.x() - centres[i].x(), r + 1e-9);
    EXPECT_NEAR(a.parts[1 + i].transform(2, 3), -0.01, 1e-12);
  }
  EXPECT_NEAR(a.parts[3].transform(0, 0), 0.0, 1e-12);  // turned: x axis -> y axis
  EXPECT_NEAR(a.parts[3].transform(1, 0), 1.0, 1e-12);
  EXPECT_TRUE(l.validation.interpenetrations.empty());  // pins flush in their holes
  EXPECT_GT(tess, 0);
  // Relative to the file's diagonal (200 x 100 x 40 mm with the pins), in metres.
  EXPECT_NEAR(tess, 2e-4 * std::sqrt(0.2 * 0.2 + 0.1 * 0.1 + 0.04 * 0.04), 1e-7);
}

TEST(StepAssembly, AnfUnitsConvertAndTheTessellationToleranceIsUsed) {
  ScratchDir dir;
  const auto generated = datasets::GenerateStepAssembly(dir.path());
  WriteFile(dir / "pinned_plate.anf", "units mm 1\npressfit pin plate 0 0 1\n");
  ParallelContext parallel(2);
  io::LoadRequest request;
  request.input = generated.entry;
  request.tessellation.linear_deflection_mm = 0.5;
  const Assembly coarse = io::LoadAssembly(request, parallel).assembly;
  EXPECT_EQ(coarse.units.name, "mm");
  ExpectBounds(coarse.parts[0].bounds, Vec3(0, 0, 0), Vec3(200, 100, 10), 1e-6);
  // 0.5 mm is asked for, but no part's deflection exceeds 0.5% of its own diagonal or of a
  // neighbour's: the pins (10 x 10 x 40 mm) cap their own and the plate's they stand in.
  const double pin_cap = 0.005 * std::sqrt(10.0 * 10.0 + 10.0 * 10.0 + 40.0 * 40.0);
  EXPECT_NEAR(coarse.tessellation_tolerance(), pin_cap, 1e-6);
  for (const Part& p : coarse.parts) EXPECT_NEAR(p.deflection, pin_cap, 1e-6) << p.name;
  EXPECT_EQ(coarse.declarations.fits.size(), 4u);
  request.tessellation.linear_deflection_mm = 0.01;
  request.tessellation.angular_deflection = 0.1;
  const Assembly fine = io::LoadAssembly(request, parallel).assembly;
  EXPECT_GT(fine.parts[1].mesh.triangles.size(), 2 * coarse.parts[1].mesh.triangles.size());
  for (const Part& p : fine.parts) EXPECT_DOUBLE_EQ(p.deflection, 0.01) << p.name;
}

TEST(Validation, PinsInPlateInterfereOnlyWithoutDeclaredFits) {
  for (bool declared : {false, true}) {
    ScratchDir dir;
    const auto generated = datasets::GeneratePinsInPlate(dir.path(), 3, declared);
    const Loaded l = LoadAndValidate(generated.entry);
    EXPECT_EQ(Names(l.assembly), generated.part_names);
    EXPECT_EQ(l.validation.interpenetrations.size(), declared ? 0u : 3u);
    for (const Interpenetration& i : l.validation.interpenetrations) {
      EXPECT_EQ(i.part_a, 0);
      // 0.02 through the hole's walls, up to 0.02 * sqrt(2) at its corners.
      EXPECT_GE(i.max_depth, 0.02 - 1e-9);
      EXPECT_LE(i.max_depth, 0.02 * std::sqrt(2.0) + 1e-9);
    }
    EXPECT_EQ(l.diagnostics.CountOf("open-mesh"), 0);
  }
}

TEST(Validation, DegenerateTrianglesAreDroppedOpenAndNonManifoldMeshesWarned) {
  ScratchDir dir;
  TriangleMesh box = datasets::BoxMesh(Vec3::Zero(), Vec3::Ones());
  box.triangles.push_back({0, 1, 1});  // repeated index
  box.vertices.push_back(Vec3(0.5, 0, 0));
  box.triangles.push_back({0, 1, 8});  // collinear: zero area
  datasets::WriteMesh(box, dir / "degenerate.obj", datasets::MeshFormat::kObj);
  TriangleMesh open = datasets::BoxMesh(Vec3(2, 0, 0), Vec3(3, 1, 1));
  open.triangles.resize(10);
  datasets::WriteMesh(open, dir / "open.obj", datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::VoxelSurfaceMesh({2, 2, 1}, 1.0, Vec3(5, 0, 0),
                                                 [](int i, int j, int) { return i == j; }),
                      dir / "edgy.obj", datasets::MeshFormat::kObj);
  const Loaded l = LoadAndValidate(dir.path());
  const int degenerate = l.assembly.FindPart("degenerate");
  EXPECT_EQ(l.validation.meshes[degenerate].degenerate_triangles_dropped, 2u);
  EXPECT_EQ(l.assembly.parts[degenerate].mesh.triangles.size(), 12u);
  EXPECT_EQ(l.validation.meshes[l.assembly.FindPart("open")].boundary_edges, 4u);
  EXPECT_EQ(l.validation.meshes[l.assembly.FindPart("edgy")].non_manifold_edges, 1u);
  EXPECT_EQ(l.diagnostics.CountOf("degenerate-triangles"), 1);
  EXPECT_EQ(l.diagnostics.CountOf("open-mesh"), 1);
  EXPECT_EQ(l.diagnostics.CountOf("non-manifold-mesh"), 1);
  for (const Warning& w : l.diagnostics.warnings()) {
    if (w.code == "degenerate-triangles") {
      EXPECT_EQ(w.count, 2);
    }
  }
}

TEST(Validation, ResultsDoNotDependOnTheThreadCount) {
  ScratchDir dir;
  const auto generated = datasets::GeneratePinsInPlate(dir.path(), 6, false);
  const Loaded one = LoadAndValidate(generated.entry, 1);
  const Loaded two = LoadAndValidate(generated.entry, 2);
  EXPECT_EQ(Names(one.assembly), Names(two.assembly));
  ASSERT_EQ(one.diagnostics.warnings().size(), two.diagnostics.warnings().size());
  for (std::size_t i = 0; i < one.diagnostics.warnings().size(); ++i) {
    EXPECT_EQ(one.diagnostics.warnings()[i].message, two.diagnostics.warnings()[i].message);
  }
  for (std::size_t i = 0; i < one.assembly.parts.size(); ++i) {
    EXPECT_EQ(one.assembly.parts[i].mesh.vertices, two.assembly.parts[i].mesh.vertices);
  }
}

TEST(SharedData, As1StepLoadsEighteenNamedPartsWithPlausibleBounds) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  const Loaded l = LoadAndValidate(shared / "step" / "as1-oc-214.stp");
  const Assembly& a = l.assembly;
  ASSERT_EQ(a.parts.size(), 18u);
  EXPECT_EQ(a.units.name, "mm");
  std::map<std::string, int> products;
  for (const Part& p : a.parts) ++products[p.base_name];
  EXPECT_EQ(products, (std::map<std::string, int>{
                          {"bolt", 6}, {"l-bracket", 2}, {"nut", 8}, {"plate", 1}, {"rod", 1}}));
  const Bounds all = a.bounds();
  EXPECT_GT(all.diagonal(), 100.0);  // mm, not metres or inches
  EXPECT_LT(all.diagonal(), 1000.0);
  const Part& plate = a.parts[a.FindPart("plate_11")];
  for (const Part& p : a.parts) {
    EXPECT_FALSE(p.bounds.empty());
    EXPECT_GT(p.mesh.triangles.size(), 10u) << p.name;
    if (p.base_name == "nut") {
      EXPECT_LT(p.bounds.diagonal(), 0.3 * plate.bounds.diagonal());
    }
  }
  EXPECT_TRUE(l.validation.interpenetrations.empty());  // flush contacts within tolerance
}

// S1's meshes: HEAD_BACK_05's tessellation folds through itself near MAINBODY_FRONT_06, which
// a first-hit inside test took for a 3 mm interference (the exact solids do not meet), and
// HEAD_FRONT_04 lies wholly inside HEAD_BACK_05 (their exact common is HEAD_FRONT_04 whole).
TEST(SharedData, S1ReportsThePartInsideAnotherAndNoFoldedSurfaceInterference) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  const Loaded l = LoadAndValidate(shared / "step" / "trj3_s1-ct-214.stp");
  const Assembly& a = l.assembly;
  const int head_front = a.FindPart("HEAD_FRONT_04"), head_back = a.FindPart("HEAD_BACK_05");
  const int body_front = a.FindPart("MAINBODY_FRONT_06");
  ASSERT_GE(head_front, 0);
  ASSERT_GE(head_back, 0);
  ASSERT_GE(body_front, 0);
  const auto find = [&](int x, int y) -> const Interpenetration* {
    for (const Interpenetration& i : l.validation.interpenetrations) {
      if (i.part_a == std::min(x, y) && i.part_b == std::max(x, y)) return &i;
    }
    return nullptr;
  };
  EXPECT_EQ(find(head_back, body_front), nullptr);
  const Interpenetration* inside = find(head_front, head_back);
  ASSERT_NE(inside, nullptr);
  EXPECT_EQ(inside->inside, head_front);
  EXPECT_EQ(l.diagnostics.CountOf("part-inside-part"), 1);
}

TEST(SharedData, AsapBeamPostsStandInsideTheBase) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  const Loaded l = LoadAndValidate(shared / "asap_beam");
  const Assembly& a = l.assembly;
  ASSERT_EQ(a.parts.size(), 5u);
  EXPECT_EQ(Names(a), (std::vector<std::string>{"0", "1", "2", "3", "6"}));
  const Bounds base = a.parts[a.FindPart("6")].bounds;
  for (const char* post : {"2", "3"}) {
    const Bounds b = a.parts[a.FindPart(post)].bounds;
    EXPECT_GE(b.min.x(), base.min.x()) << post;
    EXPECT_LE(b.max.x(), base.max.x()) << post;
    EXPECT_GE(b.min.y(), base.min.y()) << post;
    EXPECT_LE(b.max.y(), base.max.y()) << post;
    EXPECT_NEAR(b.min.z(), base.min.z(), 0.05) << post;  // down through the base
    EXPECT_GT(b.max.z(), base.max.z() + 5.0) << post;    // and standing well above it
  }
  // The top beams rest above the base, across the posts.
  for (const char* beam : {"0", "1"}) {
    EXPECT_GT(a.parts[a.FindPart(beam)].bounds.min.z(), base.max.z());
  }
  EXPECT_TRUE(l.validation.interpenetrations.empty());
}

}  // namespace
}  // namespace archimedes
