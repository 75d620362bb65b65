#pragma once
// A folder of scans matched to a trajectory.
//
// The scans are the folder's regular files ending in .ply, .pcd or .bin (any case); other files,
// hidden files (a name starting with '.') and sub-folders are not scans. Each scan is matched to
// one pose of the trajectory in one of two ways:
//  - by index: the scans in file-name order (byte order of the names, so that zero-padded
//    numbers such as KITTI's 000123.bin sort right), scan i to the trajectory's pose i;
//  - by timestamp: the scans in the order of the timestamps in their names, each to the pose of
//    the nearest timestamp, which must be at most max_time_difference away (0.02 s by default,
//    as TUM's associate.py); no two scans may match the same pose.
// A file name's timestamp: the name without its extension (the last '.' part), then the part of
// it after its last '_' (all of it when it has none), when that part is digits, '.', digits:
// `1234.567.ply` -> 1234.567, `scan_000123_1234.567.bin` -> 1234.567, `cloud_1234.567890123.pcd`
// -> 1234.567890123; `000123.bin` and `scan_7.ply` have none (an index is not a time).
// ScanMatchRule::automatic matches by timestamp when every scan's name has one, else by index.
// Either way there may not be more scans than poses.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxprm/sensor/trajectory.h"

namespace voxprm {

enum class ScanMatchRule { automatic, by_index, by_timestamp };

struct ScanMatchOptions {
  ScanMatchRule rule{ScanMatchRule::automatic};
  double max_time_difference{0.02};  ///< seconds, for matching by timestamp
};

struct MatchedScan {
  std::filesystem::path file;
  std::size_t pose_index{0};        ///< into the trajectory
  std::optional<double> name_time;  ///< the timestamp in the file name, if any
};

struct ScanSet {
  ScanMatchRule matched_by{ScanMatchRule::by_index};  ///< by_index or by_timestamp
  std::vector<MatchedScan> scans;                     ///< in matching order
  std::uint64_t other_files{0};  ///< regular files of the folder that are not scans
};

/// The timestamp in `file`'s name (see above), or none.
[[nodiscard]] std::optional<double> timestampInName(const std::filesystem::path& file);

/// The scan files of `folder`, sorted by name. @throws InputError when the folder cannot be
///         read or holds no scan; `other_files`, when given, receives the count of other files.
[[nodiscard]] std::vector<std::filesystem::path> listScanFiles(
    const std::filesystem::path& folder, std::uint64_t* other_files = nullptr);

/// Lists `folder`'s scans and matches them to `trajectory` (read from `trajectory_name`, which
/// names it in messages). @throws InputError: more scans than poses, a name without a timestamp
///         when matching by timestamp is asked for, a scan with no pose near enough, two scans
///         matching one pose.
[[nodiscard]] ScanSet matchScans(const std::filesystem::path& folder,
                                 const std::vector<StampedPose>& trajectory,
                                 const std::string& trajectory_name,
                                 const ScanMatchOptions& options = {});

}  // namespace voxprm
