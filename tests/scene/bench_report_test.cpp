// The bench report page: the data goes in whole (a "</script>" inside a string cannot end its
// element early), the bundled script follows it, nothing can be fetched, and data that is not
// the report's object is refused with one message.
#include "voxprm/scene/bench_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {

const std::string kData =
    R"({"title":"t </script><b>x","version":"0","problems":[{"name":"Easy","time_limit_s":1}],)"
    R"("configs":[],"runs":[],"summary":[]})";

class BenchReport : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!benchReportAvailable()) {
      try {
        (void)benchReportPage(kData);
        ADD_FAILURE() << "no InputError without the bundle";
      } catch (const InputError& e) {
        EXPECT_STREQ(e.what(),
                     "voxprm was built without the bench report (npm not found at build time)");
      }
      GTEST_SKIP() << "voxprm was built without the report bundle (no npm at build time)";
    }
  }
};

TEST_F(BenchReport, EmbedsTheDataWholeBeforeTheScript) {
  const std::string page = benchReportPage(kData);
  const std::string open = R"(<script id="voxprm-bench" type="application/json">)";
  const std::size_t at = page.find(open);
  ASSERT_NE(at, std::string::npos);
  const std::size_t begin = at + open.size();
  const std::size_t end = page.find("</script>", begin);
  ASSERT_NE(end, std::string::npos);
  // The first "</script>" after the data's start ends the data: the one inside the title is
  // written as "<\/script>", which parses back to the same JSON.
  EXPECT_EQ(nlohmann::json::parse(page.substr(begin, end - begin)), nlohmann::json::parse(kData));
  // The title is escaped, the script is the non-empty bundle after the data.
  EXPECT_NE(page.find("<title>t &lt;/script&gt;&lt;b&gt;x - voxprm</title>"), std::string::npos);
  const std::size_t script = page.find("<script>\n", end);
  ASSERT_NE(script, std::string::npos);
  EXPECT_GT(page.find("\n</script>", script) - script, 10000u);  // Chart.js is far larger
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
}

TEST_F(BenchReport, RefusesDataThatIsNotTheReportsObject) {
  for (const std::string bad :
       {"[]", "not json", R"({"title":"t","problems":[],"configs":[],"runs":[]})",
        R"({"title":1,"problems":[],"configs":[],"runs":[],"summary":[]})",
        R"({"title":"t","problems":{},"configs":[],"runs":[],"summary":[]})"}) {
    try {
      (void)benchReportPage(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(),
                   "bench report data: not a JSON object with a title and problems, configs, "
                   "runs and summary arrays")
          << bad;
    }
  }
}

}  // namespace
}  // namespace voxprm
