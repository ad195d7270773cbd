// The report's HTML as written: escaping, inlined assets, display simplification, and that
// `plan` writes it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "archimedes/datasets/generators.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/reports/report.h"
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

}  // namespace
}  // namespace archimedes::reports
