// The report's HTML as written: escaping, inlined assets, display simplification, and that
// `plan` writes it.
#include "archimedes/reports/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "archimedes/datasets/generators.h"
#include "archimedes/pipelines/plan.h"
#include "display_mesh.h"
#include "test_support.h"

namespace archimedes::reports {
namespace {

TEST(ReportEscaping, HtmlAndScriptJson) {
  EXPECT_EQ(EscapeHtml("<img src=x onerror=alert(1)> & \"q\" 'a'"),
            "&lt;img src=x onerror=alert(1)&gt; &amp; &quot;q&quot; &#39;a&#39;");
  EXPECT_EQ(EscapeJsonForScript("{\"n\":\"</script><b>&\"}"),
            "{\"n\":\"\\u003c/script\\u003e\\u003cb\\u003e\\u0026\"}");
  EXPECT_EQ(EscapeJsonForScript("\"a\xe2\x80\xa8z\xe2\x80\xa9\""), "\"a\\u2028z\\u2029\"");
}

TEST(DisplayMeshes, SimplifiedOnlyBeyondTheBudget) {
  const TriangleMesh fine = datasets::CylinderMesh(Vec3::Zero(), 1.0, 2.0, 2000);
  const DisplayShapes kept = InstancedDisplayMeshes({&fine}, fine.triangles.size());
  EXPECT_FALSE(kept.simplified);
  EXPECT_EQ(kept.shapes[0].indices.size(), fine.triangles.size() * 3);
  EXPECT_EQ(kept.shown_triangles, fine.triangles.size());
  const DisplayShapes reduced = InstancedDisplayMeshes({&fine}, 1000);
  EXPECT_TRUE(reduced.simplified);
  EXPECT_LE(reduced.shown_triangles, 1000u);
  EXPECT_GT(reduced.shown_triangles, 100u);
}

// Copies of one mesh moved anywhere are one shape placed at their offsets; a mesh that differs
// (turned, or scaled by a part in a million) is a shape of its own.
TEST(DisplayMeshes, CopiesUpToATranslationShareOneShape) {
  const TriangleMesh pin = datasets::CylinderMesh(Vec3(0.1, 0.2, 0.3), 1.0, 5.0, 24);
  TriangleMesh moved = pin, far = pin, turned = pin, scaled = pin;
  moved.Transform(
      (Eigen::Matrix4d() << 1, 0, 0, 7.25, 0, 1, 0, -3, 0, 0, 1, 11, 0, 0, 0, 1).finished());
  far.Transform(
      (Eigen::Matrix4d() << 1, 0, 0, 1e4, 0, 1, 0, 0, 0, 0, 1, -2e4, 0, 0, 0, 1).finished());
  turned.Transform(
      (Eigen::Matrix4d() << 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1).finished());
  scaled.Scale(1.000001);
  const std::vector<const TriangleMesh*> meshes = {&pin, &moved, &turned, &far, &scaled};
  const DisplayShapes shapes = InstancedDisplayMeshes(meshes, 1'000'000);
  ASSERT_EQ(shapes.shapes.size(), 3u);
  EXPECT_EQ(shapes.shape_of, (std::vector<int>{0, 0, 1, 0, 2}));
  EXPECT_EQ(shapes.shown_triangles, 5 * pin.triangles.size());
  // Each mesh is its shape at its offset, vertex for vertex.
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const DisplayMesh& shape = shapes.shapes[shapes.shape_of[i]];
    ASSERT_EQ(shape.positions.size(), meshes[i]->vertices.size() * 3);
    for (std::size_t v = 0; v < meshes[i]->vertices.size(); ++v) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(shape.positions[3 * v + k] + shapes.offset_of[i][k], meshes[i]->vertices[v][k],
                    1e-5 * std::max(1.0, std::abs(meshes[i]->vertices[v][k])))
            << "mesh " << i << " vertex " << v;
      }
    }
  }
}

TEST(Report, PlanWritesASelfContainedPageWithEscapedNames) {
  testing::ScratchDir dir;
  const auto g = datasets::GeneratePatternWheel(dir / "in");
  pipelines::PlanRequest request;
  request.load.input = g.entry;
  request.out_dir = dir / "out";
  const auto outcome = pipelines::RunPlan(request);
  ASSERT_EQ(outcome.report_path, dir / "out" / "report.html");
  const std::string html = testing::ReadFile(outcome.report_path);
  EXPECT_TRUE(html.starts_with("<!DOCTYPE html>"));
  for (const char* marker : {"@TITLE@", "/*@CSS@*/", "@DATA@", "//@THREE@", "//@ORBIT@", "//@APP@"}) {
    EXPECT_EQ(html.find(marker), std::string::npos) << marker;
  }
  EXPECT_NE(html.find("THREE.OrbitControls"), std::string::npos);
  EXPECT_NE(html.find("REVISION"), std::string::npos);  // three.js itself
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"));  // no fetched URLs
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  // The data block holds the part names and the plan, with no raw '<' inside it.
  const std::size_t data = html.find("<script type=\"application/json\" id=\"archimedes-data\">");
  ASSERT_NE(data, std::string::npos);
  const std::size_t end = html.find("</script>", data);
  const std::string json = html.substr(data, end - data).substr(html.find('>', data) - data + 1);
  EXPECT_EQ(json.find('<'), std::string::npos);
  EXPECT_NE(json.find("\"hipin_06\""), std::string::npos);
  EXPECT_NE(json.find("(invert SubAssemblySet: a2_01"), std::string::npos);
}

// RFC 4648 with padding, decoded independently of the writer's encoder.
std::vector<std::uint8_t> FromBase64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    buffer = (buffer << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

// The data the page carries (its JSON script element).
nlohmann::json PageData(const std::filesystem::path& report) {
  const std::string html = testing::ReadFile(report);
  const std::size_t start = html.find('>', html.find("id=\"archimedes-data\"")) + 1;
  return nlohmann::json::parse(html.substr(start, html.find("</script>", start) - start));
}

// A 6 x 6 x 3 grid of blocks (216 parts), planned with its report.
pipelines::PlanOutcome PlanBlockGrid(const testing::ScratchDir& dir) {
  const auto g = datasets::GenerateBlockGrid(dir / "in", 6, 6, 3);
  pipelines::PlanRequest request;
  request.load.input = g.entry;
  request.out_dir = dir / "out";
  return pipelines::RunPlan(request);
}

// The report carries each direction's relation as compressed rows (per mover, its number of
// blockers, then the gaps between them, as LEB128 varints): decoded, it is exactly the run's
// relation, and it holds about a byte a blocked pair, not N^2 bits (a 1,000-part relation is
// 26 x 125 kB as bits).
TEST(Report, CarriesTheRelationAsCompressedRows) {
  testing::ScratchDir dir;
  const pipelines::PlanOutcome outcome = PlanBlockGrid(dir);
  const nlohmann::json data = PageData(outcome.report_path);
  const BlockingRelation& relation = outcome.removability.blocking;
  const int n = relation.parts();
  ASSERT_EQ(n, 216);
  ASSERT_EQ(data["blocking"].size(), static_cast<std::size_t>(relation.directions()));
  std::size_t pairs = 0, bytes_total = 0;
  for (int d = 0; d < relation.directions(); ++d) {
    const std::vector<std::uint8_t> bytes = FromBase64(data["blocking"][d].get<std::string>());
    bytes_total += bytes.size();
    std::size_t at = 0;
    const auto varint = [&]() {
      std::uint64_t value = 0;
      for (int shift = 0;; shift += 7) {
        EXPECT_LT(at, bytes.size());
        if (at >= bytes.size()) return std::uint64_t{0};
        const std::uint8_t b = bytes[at++];
        value |= static_cast<std::uint64_t>(b & 0x7f) << shift;
        if (!(b & 0x80)) return value;
      }
    };
    for (int a = 0; a < n; ++a) {
      std::vector<char> listed(n, 0);
      const std::uint64_t count = varint();
      std::int64_t b = -1;
      for (std::uint64_t k = 0; k < count; ++k) {
        const std::uint64_t gap = varint();
        EXPECT_GE(gap, 1u);  // increasing
        b += static_cast<std::int64_t>(gap);
        ASSERT_LT(b, n);
        listed[b] = 1;
      }
      for (int other = 0; other < n; ++other) {
        EXPECT_EQ(listed[other] != 0, relation.Get(d, a, other))
            << "direction " << d << ", " << a << " by " << other;
      }
      pairs += count;
    }
    EXPECT_EQ(at, bytes.size());  // nothing after the last row
  }
  EXPECT_EQ(pairs, relation.Count());
  EXPECT_GT(pairs, 1000u);
  EXPECT_LT(bytes_total, 2 * pairs + relation.directions() * n);
}

// The page carries each distinct shape once and every part as a shape and an offset: the
// grid's 108 blocks are one shape and its 108 pins another, and each part's shape at its offset
// is its mesh.
TEST(Report, CopiesOfAShapeCarryItOnce) {
  testing::ScratchDir dir;
  const pipelines::PlanOutcome outcome = PlanBlockGrid(dir);
  const nlohmann::json data = PageData(outcome.report_path);
  ASSERT_EQ(data["shapes"].size(), 2u);
  ASSERT_EQ(data["parts"].size(), outcome.assembly.parts.size());
  for (std::size_t i = 0; i < outcome.assembly.parts.size(); ++i) {
    EXPECT_EQ(data["parts"][i]["shape"], i % 2) << i;  // block, pin, block, ...
  }
  std::vector<std::vector<float>> shapes;
  for (const nlohmann::json& shape : data["shapes"]) {
    const std::vector<std::uint8_t> bytes = FromBase64(shape["positions"].get<std::string>());
    std::vector<float>& positions = shapes.emplace_back(bytes.size() / sizeof(float));
    std::memcpy(positions.data(), bytes.data(), bytes.size());
  }
  for (std::size_t i = 0; i < outcome.assembly.parts.size(); ++i) {
    const nlohmann::json& part = data["parts"][i];
    const TriangleMesh& mesh = outcome.assembly.parts[i].mesh;
    const std::vector<float>& positions = shapes.at(part["shape"].get<std::size_t>());
    ASSERT_EQ(positions.size(), mesh.vertices.size() * 3) << i;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(positions[3 * v + k] + part["offset"][k].get<double>(), mesh.vertices[v][k],
                    1e-5)
            << "part " << i << " vertex " << v;
      }
    }
  }
}

// A plan's steps name the parts that move, not those already in place: their data grows with
// the plan's length, not its square (a 10,648-part plan's page passed 350 MB and the write
// stage ran out of memory).
TEST(Report, StepsNameOnlyTheirMovingParts) {
  testing::ScratchDir dir;
  const pipelines::PlanOutcome outcome = PlanBlockGrid(dir);
  ASSERT_FALSE(outcome.sequences.ranked.empty());
  const nlohmann::json data = PageData(outcome.report_path);
  const nlohmann::json& steps = data["ranked"][0]["steps"];
  ASSERT_EQ(steps.size(), outcome.sequences.ranked.front().steps.size());
  std::vector<int> placed;
  for (const nlohmann::json& step : steps) {
    ASSERT_EQ(step["kind"], "mate");
    EXPECT_FALSE(step.contains("fixed"));
    for (const nlohmann::json& p : step["moving"]) placed.push_back(p.get<int>());
  }
  // Each of the 216 parts is placed once.
  std::sort(placed.begin(), placed.end());
  ASSERT_EQ(placed.size(), 216u);
  for (int p = 0; p < 216; ++p) EXPECT_EQ(placed[p], p);
}

}  // namespace
}  // namespace archimedes::reports
