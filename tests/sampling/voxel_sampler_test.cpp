// The voxel samplers' settings: each mode's defaults, field by field, and the voxel maps the
// modes build with them; the settings table, the messages of bad settings and the help text.
#include <gtest/gtest.h>

#include <charconv>
#include <set>
#include <sstream>
#include <string>

#include "../support/input_error.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {
namespace {

// The shortest text that reads back as the same double.
std::string num(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

// Every setting of a config as "field=value", in declaration order, a line for each group: the
// map, the weights, the mixture and the bridge tests, the candidates, the rest.
std::string describe(const VoxelSamplerConfig& c) {
  std::ostringstream s;
  s << "mode=" << voxelModeName(c.mode) << " cells_longest_axis=" << c.cells_longest_axis
    << " relaxation=" << c.relaxation << " border_as_obstacle=" << c.border_as_obstacle << "\n";
  s << "band_width_voxels=" << num(c.band_width_voxels)
    << " clearance_alpha=" << num(c.clearance_alpha) << " robot_aware=" << c.robot_aware << "\n";
  s << "uniform_fraction=" << num(c.uniform_fraction)
    << " gaussian_fraction=" << num(c.gaussian_fraction)
    << " bridge_fraction=" << num(c.bridge_fraction) << " late_bridge_fraction="
    << (c.late_bridge_fraction ? num(*c.late_bridge_fraction) : std::string("unset"))
    << " late_after=" << c.late_after << " bridge_sigma_radii=" << num(c.bridge_sigma_radii)
    << " bridge_near_radii=" << num(c.bridge_near_radii) << "\n";
  s << "dither_sigma_voxels=" << num(c.dither_sigma_voxels)
    << " refine_attempts=" << c.refine_attempts
    << " refine_rotation_rad=" << num(c.refine_rotation_rad)
    << " aligned_fraction=" << num(c.aligned_fraction)
    << " aligned_jitter_rad=" << num(c.aligned_jitter_rad)
    << " passage_fraction=" << num(c.passage_fraction) << "\n";
  s << "triangle_verdicts=" << c.triangle_verdicts << " attempts=" << c.attempts
    << " threads=" << c.threads << " memory_limit_bytes=" << c.memory_limit_bytes
    << " free_seeds_world=" << c.free_seeds_world.size() << "\n";
  return s.str();
}

// The report's sampler, as medial and as medial-band: medial voxels (or the band) thinned by
// clearance, nothing else.
std::string reportDefaults(const std::string& mode) {
  return "mode=" + mode +
         " cells_longest_axis=128 relaxation=2 border_as_obstacle=0\n"
         "band_width_voxels=3 clearance_alpha=1 robot_aware=0\n"
         "uniform_fraction=0 gaussian_fraction=0 bridge_fraction=0 late_bridge_fraction=unset "
         "late_after=3000 bridge_sigma_radii=0 bridge_near_radii=0\n"
         "dither_sigma_voxels=0 refine_attempts=0 refine_rotation_rad=0.3 aligned_fraction=0 "
         "aligned_jitter_rad=0.2 passage_fraction=0\n"
         "triangle_verdicts=1 attempts=100 threads=1 memory_limit_bytes=8589934592 "
         "free_seeds_world=0\n";
}

const std::string kVoxelDefaults =
    "mode=voxel cells_longest_axis=80 relaxation=4 border_as_obstacle=0\n"
    "band_width_voxels=8 clearance_alpha=0.5 robot_aware=1\n"
    "uniform_fraction=0.25 gaussian_fraction=0.25 bridge_fraction=0 late_bridge_fraction=0.5 "
    "late_after=3000 bridge_sigma_radii=0 bridge_near_radii=1\n"
    "dither_sigma_voxels=0 refine_attempts=4 refine_rotation_rad=0.3 aligned_fraction=0.25 "
    "aligned_jitter_rad=0.2 passage_fraction=0.5\n"
    "triangle_verdicts=1 attempts=100 threads=1 memory_limit_bytes=8589934592 "
    "free_seeds_world=0\n";

TEST(VoxelSamplerConfig, EachModesDefaults) {
  EXPECT_EQ(describe(VoxelSamplerConfig::forMode(VoxelSamplerMode::kMedial)),
            reportDefaults("medial"));
  EXPECT_EQ(describe(VoxelSamplerConfig::forMode(VoxelSamplerMode::kMedialBand)),
            reportDefaults("medial-band"));
  EXPECT_EQ(describe(VoxelSamplerConfig::forMode(VoxelSamplerMode::kVoxel)), kVoxelDefaults);
}

// What each mode builds with its defaults (no resolution, relaxation or settings given): a
// 10 x 4 x 4 space split by a wall with a slot: the grid, relaxation, metric, solid fill, medial
// distance and the candidate voxels, which the band, the thinning and the robot-aware weight
// decide.
TEST(VoxelSamplerConfig, EachModesMapAndCandidates) {
  const TriangleMesh robot = makeBox(Vec3::Constant(-0.15), Vec3::Constant(0.15));
  TriangleMesh world = makeBox(Vec3(4, 0, 0), Vec3(6, 1.7, 4));
  world.append(makeBox(Vec3(4, 2.3, 0), Vec3(6, 4, 4)));
  const Se3Space space(Aabb{Vec3::Zero(), Vec3(10, 4, 4)});
  const MeshChecker checker(robot, world, space);
  const SamplerContext ctx{checker, robot, world, 1, {Vec3(2, 2, 2), Vec3(8, 2, 2)}};
  struct Expected {
    std::string name, dims;
    int relaxation;
    bool medial_distance, certifier;
    std::size_t medial, candidates;
  };
  for (const Expected& e : {Expected{"medial", "128 x 52 x 52", 2, false, false, 104, 104},
                            Expected{"medial-band", "128 x 52 x 52", 2, true, false, 104, 1872},
                            Expected{"voxel", "80 x 32 x 32", 4, true, true, 48, 6226}}) {
    const PreparedSampler p = prepareSampler(e.name, ctx);
    ASSERT_NE(p.voxel_map, nullptr) << e.name;
    EXPECT_EQ(p.voxel_map->grid().dimsString(), e.dims) << e.name;
    EXPECT_EQ(p.voxel_map->relaxation(), e.relaxation) << e.name;
    EXPECT_EQ(p.voxel_map->metric(), Metric::euclidean) << e.name;
    EXPECT_EQ(!p.voxel_map->medialDistance().empty(), e.medial_distance) << e.name;
    EXPECT_GT(p.voxel_map->stats().filled_voxels, 0u) << e.name;
    EXPECT_EQ(p.voxel_map->nearestObstacle().empty(), true) << e.name;
    EXPECT_EQ(p.certifier != nullptr, e.certifier) << e.name;
    EXPECT_EQ(p.medial_voxels, e.medial) << e.name;
    EXPECT_EQ(p.candidate_voxels, e.candidates) << e.name;
  }
}

// Every key once, every field once, and each setting reads back what it sets.
TEST(VoxelSamplerSettings, OneKeyPerFieldAndEachSetsItsField) {
  std::set<std::string> keys;
  std::vector<VoxelSamplerSetting::Field> fields;
  using Kind = VoxelSamplerSetting::Kind;
  for (const VoxelSamplerSetting& s : voxelSamplerSettings()) {
    EXPECT_TRUE(keys.insert(std::string(s.key)).second) << s.key;
    EXPECT_EQ(std::count(fields.begin(), fields.end(), s.field), 0) << s.key;
    fields.push_back(s.field);
    VoxelSamplerConfig c;
    // A value none of the defaults has: a flag flipped.
    const double v = s.kind == Kind::kWhole  ? static_cast<double>(s.range.lo + 1)
                     : s.kind == Kind::kFlag ? (s.get(c) == 0.0 ? 1.0 : 0.0)
                                             : 0.125;
    ASSERT_NE(s.get(c), v) << s.key;
    s.set(c, v);
    EXPECT_EQ(s.get(c), v) << s.key;
  }
  EXPECT_EQ(keys.size(), 18u);
}

// A sampler name's settings: parsed by the table, refused with the shared messages.
TEST(VoxelSamplerSettings, ExactMessages) {
  const TriangleMesh robot = makeBox(Vec3::Constant(-0.15), Vec3::Constant(0.15));
  const TriangleMesh world = makeBox(Vec3(4, 0, 0), Vec3(6, 1.7, 4));
  const MeshChecker checker(robot, world, Se3Space(Aabb{Vec3::Zero(), Vec3(10, 4, 4)}));
  const SamplerContext ctx{checker, robot, world, 1, {Vec3(2, 2, 2)}, 16};
  const auto message = [&](const std::string& name) {
    return testing::messageOf([&] { (void)prepareSampler(name, ctx); });
  };
  EXPECT_EQ(message("voxel:colour=1"),
            "unknown voxel sampler setting 'colour' (valid: resolution, relaxation, band, alpha, "
            "uniform, gaussian, refine, dither, aligned, bridge, late_bridge, late_after, "
            "bridge_sigma, bridge_near, passage, robot_aware, border, triangles)");
  EXPECT_EQ(message("voxel:band"), "voxel sampler setting 'band' is not key=value");
  EXPECT_EQ(message("voxel:band=wide"),
            "voxel sampler setting 'band' has a non-numeric value 'wide'");
  EXPECT_EQ(message("medial:relaxation=30"),
            "voxel sampler setting 'relaxation': must be in 0..26, got 30");
  EXPECT_EQ(message("voxel:relaxation=2.5"),
            "voxel sampler setting 'relaxation': must be in 0..26, got 2.5");
  EXPECT_EQ(message("voxel:resolution=1e12"),
            "voxel sampler setting 'resolution': must be in 2..2048, got 1e+12");
  EXPECT_EQ(message("voxel:refine=-5"),
            "voxel sampler setting 'refine': must be in 0..1000, got -5");
  EXPECT_EQ(message("medial-band:band=-1"),
            "voxel sampler setting 'band': must be a finite number >= 0, got -1");
  EXPECT_EQ(message("voxel:late_bridge=1.5"),
            "voxel sampler setting 'late_bridge': must be in [0, 1], got 1.5");
  EXPECT_EQ(message("voxel:uniform=0.75,gaussian=0.5"),
            "voxel sampler setting 'gaussian': must be in [0, 0.25], got 0.5");
  EXPECT_EQ(message("voxel:uniform=0.5,bridge=0.75"),
            "voxel sampler setting 'bridge': must be in [0, 0.25], got 0.75");
  // A uniform share alone shrinks the Gaussian share to fit; any number is a flag.
  EXPECT_EQ(message("voxel:uniform=1,robot_aware=2"), "<no InputError>");
}

// One line of help per setting, with each mode's default.
TEST(VoxelSamplerSettings, HelpHasALinePerSettingWithTheModesDefaults) {
  const std::string help = voxelSamplerSettingsHelp();
  std::istringstream lines(help);
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), voxelSamplerSettings().size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_EQ(got[i].rfind("  " + std::string(voxelSamplerSettings()[i].key) + " ", 0), 0u)
        << got[i];
  EXPECT_EQ(got[0],
            "  resolution    2..2048          grid cells along the bounds' longest axis (default "
            "voxel 80, medial and medial-band 128)");
  EXPECT_EQ(got[10],
            "  late_bridge   share in [0, 1]  bridge share from 2 late_after samples on; unset "
            "when uniform, gaussian or bridge is given without it (default voxel 0.5, medial "
            "and medial-band unset)");
  EXPECT_EQ(got[11],
            "  late_after    1..1073741824    samples drawn before the bridge share moves towards "
            "late_bridge (default 3000)");
}

}  // namespace
}  // namespace voxprm
