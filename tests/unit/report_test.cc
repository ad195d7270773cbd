// The report's HTML as written: escaping, inlined assets, display simplification, and that
// `plan` writes it.
#include "archimedes/reports/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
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
  bool simplified = true;
  const auto kept = DisplayMeshes({&fine}, fine.triangles.size(), simplified);
  EXPECT_FALSE(simplified);
  EXPECT_EQ(kept[0].indices.size(), fine.triangles.size() * 3);
  const auto reduced = DisplayMeshes({&fine}, 1000, simplified);
  EXPECT_TRUE(simplified);
  EXPECT_LE(reduced[0].indices.size() / 3, 1000u);
  EXPECT_GT(reduced[0].indices.size() / 3, 100u);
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

// The report carries each direction's relation as compressed rows (row starts, then each
// mover's blockers in order): decoded, it is exactly the run's relation, and it holds 4 bytes a
// blocked pair, not N^2 bits (a 1,000-part relation is 26 x 125 kB as bits).
TEST(Report, CarriesTheRelationAsCompressedRows) {
  testing::ScratchDir dir;
  const pipelines::PlanOutcome outcome = PlanBlockGrid(dir);
  const nlohmann::json data = PageData(outcome.report_path);
  const BlockingRelation& relation = outcome.removability.blocking;
  const int n = relation.parts();
  ASSERT_EQ(n, 216);
  ASSERT_EQ(data["blocking"].size(), static_cast<std::size_t>(relation.directions()));
  std::size_t pairs = 0;
  for (int d = 0; d < relation.directions(); ++d) {
    const std::vector<std::uint8_t> bytes = FromBase64(data["blocking"][d].get<std::string>());
    ASSERT_EQ(bytes.size() % 4, 0u);
    std::vector<std::uint32_t> words(bytes.size() / 4);
    for (std::size_t i = 0; i < words.size(); ++i) {
      words[i] = bytes[4 * i] | bytes[4 * i + 1] << 8 | bytes[4 * i + 2] << 16 |
                 static_cast<std::uint32_t>(bytes[4 * i + 3]) << 24;
    }
    ASSERT_GE(words.size(), static_cast<std::size_t>(n) + 1);
    ASSERT_EQ(words[0], 0u);
    ASSERT_EQ(words[n], words.size() - (n + 1));
    for (int a = 0; a < n; ++a) {
      std::vector<char> listed(n, 0);
      for (std::uint32_t k = words[a]; k < words[a + 1]; ++k) {
        ASSERT_LT(words[n + 1 + k], static_cast<std::uint32_t>(n));
        if (k > words[a]) EXPECT_LT(words[n + k], words[n + 1 + k]);  // increasing
        listed[words[n + 1 + k]] = 1;
      }
      for (int b = 0; b < n; ++b) {
        EXPECT_EQ(listed[b] != 0, relation.Get(d, a, b))
            << "direction " << d << ", " << a << " by " << b;
      }
    }
    pairs += words[n];
  }
  EXPECT_EQ(pairs, relation.Count());
  EXPECT_GT(pairs, 1000u);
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
