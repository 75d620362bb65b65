#include "voxprm/scene/html_viewer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "synthetic_scene.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm {
namespace {

using nlohmann::json;

constexpr const char* kOpen = "<script id=\"voxprm-scene\" type=\"application/json\">";

std::string unbase64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw std::runtime_error("bad base64");
    acc = acc << 6 | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

template <class T>
std::vector<T> decode(const json& field) {
  const std::string bytes = unbase64(field.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

json sceneData(const std::string& page) {
  const std::size_t begin = page.find(kOpen);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t from = begin + std::strlen(kOpen);
  const std::size_t end = page.find("</script>", from);
  return json::parse(page.substr(from, end - from));
}

class HtmlViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!htmlViewerAvailable()) {
      try {
        (void)htmlViewerPage(test::syntheticScene());
        ADD_FAILURE() << "no InputError without the bundle";
      } catch (const InputError& e) {
        EXPECT_STREQ(e.what(),
                     "voxprm was built without the web viewer (npm not found at build time)");
      }
      GTEST_SKIP() << "voxprm was built without the viewer bundle (no npm at build time)";
    }
  }
};

TEST_F(HtmlViewerTest, PageHoldsTheSceneDataExactly) {
  const Scene s = test::syntheticScene();
  const std::string page = htmlViewerPage(s, {.duration_s = 7.5, .ghost_poses = 4});
  const json d = sceneData(page);
  EXPECT_EQ(d["title"], "synthetic");
  EXPECT_EQ(d["durationS"], 7.5);

  EXPECT_EQ(d["world"]["triangles"], s.world.size());
  const auto wp = decode<float>(d["world"]["positions"]);
  ASSERT_EQ(wp.size(), 3 * s.world.vertices.size());
  for (std::size_t i = 0; i < s.world.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(wp[3 * i + k], static_cast<float>(s.world.vertices[i][k]));
  const auto wi = decode<std::uint32_t>(d["world"]["indices"]);
  ASSERT_EQ(wi.size(), 3 * s.world.size());
  for (std::size_t t = 0; t < s.world.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(wi[3 * t + k], s.world.triangles[t][k]);
  EXPECT_EQ(decode<float>(d["robot"]["positions"]).size(), 3 * s.robot.vertices.size());

  // The path: positions, quaternions (x y z w) and the normalised arc length per waypoint.
  ASSERT_EQ(d["path"]["count"], s.path.size());
  const auto pp = decode<float>(d["path"]["positions"]);
  const auto pq = decode<float>(d["path"]["quaternions"]);
  const auto pu = decode<float>(d["path"]["u"]);
  const std::vector<double> u = pathParameters(s.path);
  ASSERT_EQ(pu.size(), s.path.size());
  for (std::size_t i = 0; i < s.path.size(); ++i) {
    EXPECT_EQ(pp[3 * i + 1], static_cast<float>(s.path[i].p.y()));
    EXPECT_EQ(pq[4 * i + 0], static_cast<float>(s.path[i].q.x()));
    EXPECT_EQ(pq[4 * i + 3], static_cast<float>(s.path[i].q.w()));
    EXPECT_EQ(pu[i], static_cast<float>(u[i]));
  }
  EXPECT_EQ(d["start"]["p"][0], s.start->p.x());
  EXPECT_EQ(d["goal"]["q"][3], s.goal->q.w());
  EXPECT_EQ(d["ghosts"].size(), 4u);

  // Point sets: colours resolved as the exporters do; the scalar range for the legend.
  ASSERT_EQ(d["pointSets"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const PointSet& p = s.point_sets[k];
    const json& j = d["pointSets"][k];
    EXPECT_EQ(j["name"], p.name);
    EXPECT_EQ(j["count"], p.positions.size());
    const auto colors = decode<std::uint8_t>(j["colors"]);
    const std::vector<Rgb8> expect = pointColors(p);
    ASSERT_EQ(colors.size(), 3 * expect.size());
    for (std::size_t i = 0; i < expect.size(); ++i)
      EXPECT_EQ((Rgb8{colors[3 * i], colors[3 * i + 1], colors[3 * i + 2]}), expect[i]);
  }
  EXPECT_EQ(d["pointSets"][0]["scalar"]["name"], "clearance (world units)");
  EXPECT_DOUBLE_EQ(d["pointSets"][0]["scalar"]["min"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(d["pointSets"][0]["scalar"]["max"].get<double>(), 0.8);
  EXPECT_FALSE(d["pointSets"][1].contains("scalar"));  // explicit colours, no legend

  ASSERT_EQ(d["lineSets"].size(), 1u);
  const auto lp = decode<float>(d["lineSets"][0]["positions"]);
  ASSERT_EQ(lp.size(), 6 * s.line_sets[0].segments.size());
  EXPECT_EQ(lp[6 * 4 + 5], static_cast<float>(s.line_sets[0].segments[4][1].z()));
  const auto lc = decode<std::uint8_t>(d["lineSets"][0]["colors"]);
  EXPECT_EQ((Rgb8{lc[9], lc[10], lc[11]}), s.line_sets[0].colors[3]);
}

TEST_F(HtmlViewerTest, SelfContainedAndOffline) {
  const std::string page = htmlViewerPage(test::syntheticScene());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("content=\"default-src 'none'; script-src 'unsafe-inline'; "),
            std::string::npos);
  // No element loads anything: no src= or href= attributes, no external script.
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("voxprmViewer"), std::string::npos);  // the bundle is inlined
  std::size_t scripts = 0;
  for (std::size_t i = page.find("</script>"); i != std::string::npos;
       i = page.find("</script>", i + 1))
    ++scripts;
  EXPECT_EQ(scripts, 2u);
}

TEST_F(HtmlViewerTest, TitleCannotBreakOutOfThePage) {
  Scene s = test::syntheticScene();
  s.title = "a</script><script>alert(1)</script>&\"";
  const std::string page = htmlViewerPage(s);
  EXPECT_NE(page.find("<title>a&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;&amp;&quot; - "
                      "voxprm</title>"),
            std::string::npos);
  std::size_t scripts = 0;
  for (std::size_t i = page.find("</script>"); i != std::string::npos;
       i = page.find("</script>", i + 1))
    ++scripts;
  EXPECT_EQ(scripts, 2u);
  EXPECT_EQ(sceneData(page)["title"], s.title);
}

TEST_F(HtmlViewerTest, EmptySceneAndBadDuration) {
  const json d = sceneData(htmlViewerPage(Scene{}));
  EXPECT_TRUE(d["world"].is_null());
  EXPECT_TRUE(d["path"].is_null());
  EXPECT_TRUE(d["start"].is_null());
  EXPECT_EQ(d["pointSets"], json::array());
  try {
    (void)htmlViewerPage(Scene{}, {.duration_s = 0.0});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "viewer duration: must be in (0, 1e6] seconds, got 0.000000");
  }
}

TEST_F(HtmlViewerTest, WritesThePageAtomically) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "voxprm_viewer_test.html";
  const Scene s = test::syntheticScene();
  writeHtmlViewer(file, s);
  EXPECT_EQ(readFile(file, "page"), htmlViewerPage(s));
  EXPECT_THROW(writeHtmlViewer("/nonexistent-dir/x.html", s), InputError);
}

}  // namespace
}  // namespace voxprm
