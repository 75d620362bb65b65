// An MPI launcher's variables: Open MPI's, PMI's and PMIx's are read, the largest size and rank
// win, a value that is no whole number is ignored. A build without MPI refuses to bench under a
// launcher of more than one rank (each rank would run the whole sweep): one line, status 2, no
// output folder; with one rank, or in an MPI build run alone, bench runs as ever.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <map>
#include <string>

#include "../../apps/voxprm/launch_env.h"
#include "cli_runner.h"

namespace voxprm {
namespace {

cli::LaunchedRanks ranksOf(const std::map<std::string, std::string>& env) {
  return cli::launchedRanks([&](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

TEST(LaunchEnv, ReadsOpenMpiPmiAndPmixVariables) {
  EXPECT_FALSE(ranksOf({}).launched);
  EXPECT_FALSE(ranksOf({{"SLURM_NTASKS", "4"}}).launched);
  const auto ompi = ranksOf({{"OMPI_COMM_WORLD_SIZE", "4"}, {"OMPI_COMM_WORLD_RANK", "3"}});
  EXPECT_TRUE(ompi.launched);
  EXPECT_EQ(ompi.size, 4);
  EXPECT_EQ(ompi.rank, 3);
  EXPECT_STREQ(ompi.size_variable, "OMPI_COMM_WORLD_SIZE");
  const auto pmi = ranksOf({{"PMI_SIZE", "2"}, {"PMI_RANK", "0"}});
  EXPECT_TRUE(pmi.launched);
  EXPECT_EQ(pmi.size, 2);
  EXPECT_EQ(pmi.rank, 0);
  EXPECT_STREQ(pmi.size_variable, "PMI_SIZE");
  const auto pmix = ranksOf({{"PMIX_RANK", "1"}});
  EXPECT_TRUE(pmix.launched);
  EXPECT_EQ(pmix.size, 0);  // PMIx does not say
  EXPECT_EQ(pmix.rank, 1);
  const auto bad = ranksOf({{"OMPI_COMM_WORLD_SIZE", "2x"}, {"PMI_RANK", "-1"}});
  EXPECT_FALSE(bad.launched);
  EXPECT_EQ(bad.size, 0);
}

TEST(LaunchEnv, BuildWithoutMpiRefusesToBenchUnderALauncher) {
  if (VOXPRM_TEST_MPI) GTEST_SKIP() << "this build has MPI: tests/mpi run bench under mpirun";
  const auto dir = testing::scratchDir() / "bench-no-mpi";
  const std::string bench = "bench " + testing::quoted(VOXPRM_DATA_DIR "/omplapp/Easy.cfg") +
                            " --no-ompl --runs 1 --ours uniform -q --out-dir " +
                            testing::quoted(dir);
  // As mpirun -n 2 would start rank 0 and rank 1 (the variables are inherited by the child).
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  ::setenv("OMPI_COMM_WORLD_RANK", "0", 1);
  const testing::CliRun rank0 = testing::runVoxprm(bench);
  ::setenv("OMPI_COMM_WORLD_RANK", "1", 1);
  const testing::CliRun rank1 = testing::runVoxprm(bench);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("OMPI_COMM_WORLD_RANK");
  EXPECT_EQ(rank0.status, 2);
  EXPECT_EQ(rank0.out, "");
  EXPECT_EQ(rank0.err,
            "voxprm: error: bench: OMPI_COMM_WORLD_SIZE=2: this voxprm was built without MPI "
            "(VOXPRM_MPI=OFF), so each rank would run the whole sweep; rebuild with "
            "libopenmpi-dev, or run without mpirun\n");
  EXPECT_EQ(rank1.status, 2);
  EXPECT_EQ(rank1.err, "");  // rank 0 alone says it
  EXPECT_FALSE(std::filesystem::exists(dir));
  // One rank: bench runs.
  ::setenv("PMI_SIZE", "1", 1);
  const testing::CliRun alone = testing::runVoxprm(bench);
  ::unsetenv("PMI_SIZE");
  EXPECT_EQ(alone.status, 0) << alone.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "runs.csv"));
}

}  // namespace
}  // namespace voxprm
