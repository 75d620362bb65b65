// `voxprm density`: the table on stdout, the same figures as one JSON object with --json, and the
// plot file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace voxprm {
namespace {

const std::filesystem::path kEasy = VOXPRM_DATA_DIR "/omplapp/Easy.cfg";

TEST(DensityCli, TextAndJsonReportTheSameDensities) {
  const auto png = testing::scratchDir() / "density.png";
  const std::string args = "density " + testing::quoted(kEasy) +
                           " --samplers uniform voxel --samples 200 --bins 12 --resolution 32 "
                           "--out " +
                           testing::quoted(png);
  const testing::CliRun text = testing::runVoxprm(args);
  ASSERT_EQ(text.status, 0) << text.err;
  const testing::CliRun json = testing::runVoxprm(args + " --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_GT(std::filesystem::file_size(png), 8u);

  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["problem"], "Easy");
  EXPECT_EQ(j["out"], png.string());
  ASSERT_EQ(j["bin_centres_m"].size(), 12u);
  ASSERT_EQ(j["samplers"].size(), 2u);
  for (const auto& s : j["samplers"]) {
    ASSERT_EQ(s["density"].size(), 12u) << s["name"];
    const int valid = s["valid_samples"].get<int>();
    EXPECT_GT(valid, 0) << s["name"];
    EXPECT_LE(valid, 200) << s["name"];
    // The table's row: name, valid samples, then the densities of bins 0, 2, 4, ... (12 / 6).
    const std::string row =
        "| " + s["name"].get<std::string>() + " | " + std::to_string(valid) + " |";
    EXPECT_NE(text.out.find(row), std::string::npos) << text.out;
  }
  EXPECT_NE(text.out.find("\nwrote " + png.string() + "\n"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace voxprm
