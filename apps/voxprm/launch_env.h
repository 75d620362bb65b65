#pragma once
// What an MPI launcher tells a process it started, read from the environment before (or
// without) MPI_Init: Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE and OMPI_COMM_WORLD_RANK;
// MPICH's Hydra and Slurm's PMI-2 set PMI_SIZE and PMI_RANK; a PMIx launcher (srun
// --mpi=pmix) sets PMIX_RANK. It lets a build without MPI refuse to run a sweep under mpirun
// (each rank would run all of it), lets an MPI build call MPI_Init only when launched (alone it
// behaves as a build without MPI), and lets ranks other than 0 keep quiet about errors that
// every rank meets alike.
#include <charconv>
#include <cstdlib>
#include <functional>
#include <string_view>
#include <system_error>
#include <utility>

namespace voxprm::cli {

struct LaunchedRanks {
  bool launched{false};           ///< some launcher variable is set
  int size{0};                    ///< the number of ranks, 0 when the launcher does not say
  int rank{0};                    ///< this process's rank (0 when not launched)
  const char* size_variable{""};  ///< the variable `size` is from ("" when none says)
};

/// The launcher's variables through `get` (getenv's signature). A value that is not a whole
/// number >= 0 counts as absent.
inline LaunchedRanks launchedRanks(const std::function<const char*(const char*)>& get) {
  auto number = [&](const char* name) -> int {
    const char* v = get(name);
    if (v == nullptr) return -1;
    const std::string_view s(v);
    int out = -1;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && out >= 0 ? out : -1;
  };
  LaunchedRanks r;
  for (const auto& [size_var, rank_var] :
       {std::pair{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"},
        std::pair{"PMI_SIZE", "PMI_RANK"}, std::pair{"", "PMIX_RANK"}}) {
    const int size = *size_var ? number(size_var) : -1;
    const int rank = number(rank_var);
    if (size < 0 && rank < 0) continue;
    r.launched = true;
    if (size > r.size) {
      r.size = size;
      r.size_variable = size_var;
    }
    if (rank > r.rank) r.rank = rank;
  }
  return r;
}

/// This process's launcher variables.
inline LaunchedRanks launchedRanks() {
  return launchedRanks([](const char* name) { return std::getenv(name); });
}

}  // namespace voxprm::cli
