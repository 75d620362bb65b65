// voxprm plan: solves an OMPL.app problem with a roadmap planner and writes the path in
// OMPL.app's .path format.
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "command.h"
#include "output_paths.h"
#include "planner_options.h"
#include "report_fields.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/core/names.h"
#include "voxprm/core/progress.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/portfolio.h"
#include "voxprm/planning/prm.h"
#include "voxprm/planning/roadmap_builder.h"
#include "voxprm/planning/rrt_connect.h"
#include "voxprm/planning/stats_fields.h"
#include "voxprm/problem/planning_setup.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/scene/gltf_export.h"
#include "voxprm/scene/html_viewer.h"
#include "voxprm/scene/ply_export.h"
#include "voxprm/scene/voxel_sets.h"
#include "voxprm/viz/plot.h"

namespace voxprm::cli {
namespace {

struct PlanOptions {
  std::string cfg;
  std::string planner{kDefaultPlanner};
  std::string sampler{"voxel"};
  // Integers as std::int64_t (planner_options.h); checkOptions puts them in range.
  std::int64_t resolution{0};   // voxel samplers: cells along the longest axis (0 = their own)
  std::int64_t relaxation{-1};  // voxel samplers: medial relaxation (-1 = the sampler's own)
  std::string html;
  std::string glb;
  std::string ply;
  std::string slices;
  std::optional<double> time_limit_s;
  std::string seed{"1"};  // parseSeed
  std::int64_t threads{2};
  std::string connect{"component"};
  std::int64_t expand_every{0};
  double rotation_weight{0.0};  // 0 = the robot's (PlannerConfig::neighbor_rotation_weight)
  std::int64_t simplify{static_cast<std::int64_t>(PlannerConfig{}.simplify_rounds)};
  std::string out;
  bool json{false};
};

/// The planner's PRM roadmap (a PRM's own, or the portfolio's PRM member's), else null.
const Prm* prmOf(const Planner& planner) {
  if (const auto* prm = dynamic_cast<const Prm*>(&planner)) return prm;
  if (const auto* pf = dynamic_cast<const Portfolio*>(&planner)) return &pf->prm();
  return nullptr;
}

/// The planner's RRT-Connect trees (its own, or the portfolio's member's), else null.
const RrtConnect* rrtOf(const Planner& planner) {
  if (const auto* rrt = dynamic_cast<const RrtConnect*>(&planner)) return rrt;
  if (const auto* pf = dynamic_cast<const Portfolio*>(&planner)) return &pf->rrtConnect();
  return nullptr;
}

/// Each live tree edge (parent to vertex) of both trees: not those cut off after failing the
/// fine re-check (RrtConnect::Tree::dead).
template <class F>
void forEachTreeEdge(const RrtConnect& rrt, F&& f) {
  for (int t = 0; t < 2; ++t) {
    const RrtConnect::Tree& tree = rrt.tree(t);
    for (std::size_t v = 1; v < tree.poses.size(); ++v)
      if (!tree.dead[v]) f(tree.poses[tree.parent[v]].p, tree.poses[v].p, t);
  }
}

// The trees' colours, apart from the roadmap's component colours: the start tree's and the goal
// tree's.
constexpr Rgb8 kTreeColor[2] = {{230, 120, 30}, {40, 150, 220}};

/// The scene of a run: the world and the robot along the path (when solved), the roadmap (edges
/// coloured by connected component) and its vertices, the RRT-Connect trees (the start tree
/// orange, the goal tree blue), and the voxel sampler's medial voxels.
Scene planScene(const Problem& pb, const PlanResult& r, const Planner& planner,
                const PreparedSampler& prepared) {
  Scene scene = sceneFromProblem(pb, r.solved() ? r.path : std::vector<Pose>{});
  if (const RrtConnect* rrt = rrtOf(planner)) {
    LineSet edges{.name = "tree edges"};
    forEachTreeEdge(*rrt, [&](const Vec3& a, const Vec3& b, int t) {
      edges.segments.push_back({a, b});
      edges.colors.push_back(kTreeColor[t]);
    });
    scene.line_sets.push_back(std::move(edges));
  }
  if (const Prm* prm = prmOf(planner)) {
    const Roadmap& map = prm->roadmap();
    // Components by a union-find over the edges (the roadmap's own may over-report).
    std::vector<std::uint32_t> parent(map.vertexCount());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    auto find = [&](std::uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    map.forEachEdge(
        [&](std::uint32_t u, std::uint32_t v, EdgeState) { parent[find(u)] = find(v); });
    std::vector<std::uint32_t> label(map.vertexCount(), 0);
    std::map<std::uint32_t, std::uint32_t> ids;
    for (std::uint32_t v = 0; v < label.size(); ++v)
      label[v] = ids.emplace(find(v), static_cast<std::uint32_t>(ids.size())).first->second;
    LineSet edges{.name = "roadmap edges"};
    map.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState) {
      edges.segments.push_back({map.pose(u).p, map.pose(v).p});
      edges.colors.push_back(categoricalColor(label[u]));
    });
    PointSet vertices{.name = "roadmap vertices"};
    for (std::uint32_t v = 0; v < map.vertexCount(); ++v) {
      vertices.positions.push_back(map.pose(v).p);
      vertices.colors.push_back(categoricalColor(label[v]));
    }
    scene.line_sets.push_back(std::move(edges));
    scene.point_sets.push_back(std::move(vertices));
  }
  if (prepared.voxel_map) {
    PointSet medial = medialPointSet(*prepared.voxel_map);
    medial.visible = false;
    scene.point_sets.push_back(std::move(medial));
  }
  return scene;
}

/// Slices through the start position of the voxel map (the voxel sampler's own, else one built
/// at 128 cells) with the roadmap and the path projected onto them.
void writePlanSlices(const std::filesystem::path& dir, const Problem& pb, const PlanResult& r,
                     const Planner& planner, const PreparedSampler& prepared) {
  std::shared_ptr<const VoxelMap> map;
  if (prepared.voxel_map) {
    map = prepared.voxel_map;
  } else {
    VoxelConfig vc;
    vc.free_seeds_world = {pb.start.p, pb.goal.p};
    map = std::make_shared<const VoxelMap>(buildVoxelMap(pb.world, pb.bounds, vc));
  }
  std::vector<Vec3> points, path;
  std::vector<std::array<Vec3, 2>> segments;
  if (const RrtConnect* rrt = rrtOf(planner)) {
    for (int t = 0; t < 2; ++t)
      if (!rrt->tree(t).poses.empty()) points.push_back(rrt->tree(t).poses[0].p);  // the roots
    forEachTreeEdge(*rrt, [&](const Vec3& a, const Vec3& b, int) {
      points.push_back(b);
      segments.push_back({a, b});
    });
  }
  if (const Prm* prm = prmOf(planner)) {
    const Roadmap& rm = prm->roadmap();
    for (std::uint32_t v = 0; v < rm.vertexCount(); ++v) points.push_back(rm.pose(v).p);
    rm.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState) {
      segments.push_back({rm.pose(u).p, rm.pose(v).p});
    });
  }
  for (const Pose& x : r.path) path.push_back(x.p);
  const OutputFolder folder("--slices", dir);
  const Vec3i at = map->grid()
                       .voxelContaining(pb.start.p)
                       .cwiseMax(0)
                       .cwiseMin(map->grid().dims() - Vec3i::Ones());
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto file = dir / (pb.name + "_roadmap_" + kAxis[a] + ".png");
    const std::string png =
        renderSliceWithRoadmapPng(*map, static_cast<SliceAxis>(a), at[a], points, segments, path);
    writeOutput("--slices", [&] { writeFileAtomic(file, png); });
  }
}

/// What a plan run did.
struct PlanReport {
  PlannerRun run{};
  double neighbor_rotation_weight{0.0};  // as the planner used it (0 given: the robot's)
  double time_limit_s{0.0};
  PlanStatus status{PlanStatus::kTimeout};
  double time_s{0.0};  // everything after loading the problem, files but the scenes included
  std::size_t medial_voxels{0};
  /// The checker's counts over the whole run: the set-up's start and goal checks and the solve.
  CheckCounters checks{};
  PlanStats stats{};  // the solve's (its preprocess_s: the set-up's)
  std::string out{};  // the path file written; empty when none was
  [[nodiscard]] bool solved() const { return status == PlanStatus::kSolved; }
};

void checkOptions(const PlanOptions& o) {
  if (o.time_limit_s) requireTimeLimit("--time-limit", *o.time_limit_s);
  (void)parseSeed("--seed", o.seed);
  requireThreadCount("--threads", o.threads);
  requireInRange("--expand-every", o.expand_every, {0, UINT32_MAX});
  if (o.resolution != 0) requireInRange("--resolution", o.resolution, kResolutionRange);
  if (o.relaxation != -1) requireInRange("--relaxation", o.relaxation, kRelaxationRange);
  requireKnown("planner", o.planner, plannerNames());
  // A sampler name may carry settings ("voxel:uniform=0.3"); prepareSampler checks those.
  requireKnown("sampler", o.sampler.substr(0, o.sampler.find(':')), samplerNames());
  requireKnown("--connect strategy", o.connect, {"all", "component"});
  requireRotationWeight(o.rotation_weight);
  requireInRange("--simplify", o.simplify, kSimplifyRange);
  requireOutputFile("--out", o.out);
  requireOutputFile("--html", o.html);
  requireOutputFile("--glb", o.glb);
  requireOutputFile("--ply", o.ply);
  requireOutputFolder("--slices", o.slices);
  if (!o.html.empty() && !htmlViewerAvailable())
    throw InputError(
        "--html: voxprm was built without the web viewer (npm not found at build time)");
}

/// Solves the problem and writes the path, the scenes and the slices that `o` asks for.
PlanReport computePlan(const PlanOptions& o) {
  checkOptions(o);  // before any mesh is loaded
  const Problem pb = loadProblem(o.cfg);
  const std::uint64_t seed = parseSeed("--seed", o.seed);
  const auto threads = static_cast<unsigned>(o.threads);
  PlanReport r{.run = {pb.name, o.cfg, o.planner, o.sampler, seed, threads},
               .time_limit_s = o.time_limit_s.value_or(defaultTimeLimitSeconds(pb))};

  const Stopwatch wall;  // everything after the problem is loaded
  // The checker (start and goal checked), the sampler, and its certificate on the checker.
  PlanningSetup setup(pb, {.sampler = o.sampler,
                           .threads = threads,
                           .resolution = static_cast<int>(o.resolution),
                           .relaxation = static_cast<int>(o.relaxation)});
  const CollisionChecker& checker = setup.checker();
  const PreparedSampler& prepared = setup.sampler();
  r.medial_voxels = prepared.medial_voxels;

  PlannerConfig config;
  config.threads = threads;
  config.seed = seed;
  config.connection =
      o.connect == "all" ? ConnectionStrategy::kAllNearest : ConnectionStrategy::kPerComponent;
  config.expand_every = static_cast<unsigned>(o.expand_every);
  config.neighbor_rotation_weight = o.rotation_weight;
  config.simplify_rounds = static_cast<unsigned>(o.simplify);
  r.neighbor_rotation_weight = RoadmapBuilder::neighborRotationWeight(checker, config);
  Progress progress("roadmap samples", 0, !quiet() && !o.json);
  config.progress = &progress;
  auto planner = makePlanner(o.planner, setup.planningContext(), config);
  const PlanResult result = planner->solve(Deadline(r.time_limit_s - wall.seconds()));
  progress.finish();
  // Start and goal were checked above, so the status is solved or timeout.
  VOXPRM_DEMAND(result.status == PlanStatus::kSolved || result.status == PlanStatus::kTimeout,
                "planner reported an invalid end after the CLI checked both");
  r.status = result.status;
  r.checks = checker.counters();
  r.stats = result.stats;
  if (result.solved() && !o.out.empty()) {
    writeOutput("--out", [&] { writePath(o.out, result.path); });
    r.out = o.out;
  }
  r.time_s = wall.seconds();
  if (!o.html.empty() || !o.glb.empty() || !o.ply.empty()) {
    const Scene scene = planScene(pb, result, *planner, prepared);
    if (!o.html.empty()) writeOutput("--html", [&] { writeHtmlViewer(o.html, scene); });
    if (!o.glb.empty()) writeOutput("--glb", [&] { writeGlb(o.glb, scene); });
    if (!o.ply.empty()) writeOutput("--ply", [&] { writePly(o.ply, scene); });
  }
  if (!o.slices.empty()) writePlanSlices(o.slices, pb, result, *planner, prepared);
  return r;
}

void printJson(const PlanReport& r) {
  nlohmann::json j;
  putFields(j, r.run);
  j["neighbor_rotation_weight"] = r.neighbor_rotation_weight;
  j["time_limit_s"] = r.time_limit_s;
  j["solved"] = r.solved();
  j["status"] = std::string(toString(r.status));
  j["time_s"] = r.time_s;
  j["medial_voxels"] = r.medial_voxels;
  putFields(j, r.checks);
  putFields(j, r.stats);
  putAlias(j, "collision_checks", "state_checks");
  putAlias(j, "fcl_checks", "fcl_calls");
  j["out"] = r.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.out);
  std::cout << j.dump() << "\n";
}

void printText(const PlanReport& r) {
  const PlanStats& s = r.stats;
  std::cout << std::fixed << std::setprecision(3);
  printHeadline(r.run, "");
  if (r.solved())
    std::cout << "solved in " << r.time_s << " s";
  else
    std::cout << "no solution within the time limit of " << r.time_limit_s << " s (ran " << r.time_s
              << " s)";
  std::cout << " (preprocessing " << s.preprocess_s << " s); roadmap " << s.roadmap_vertices
            << " vertices, " << s.roadmap_edges << " edges; " << r.checks.state_checks
            << " collision checks\n";
  if (r.solved()) {
    std::cout << "path: " << s.path_states << " states, length " << s.path_length;
    if (!r.out.empty())
      std::cout << ", written to " << r.out;
    else
      std::cout << " (not written: no --out)";
    std::cout << "\n";
  }
}

int runPlan(const PlanOptions& o) {
  const PlanReport r = computePlan(o);
  printReport(r, o.json);
  return r.solved() ? kExitSolved : kExitNoSolution;
}

const Registrar reg(
    "plan", "Solve a problem with PRM, LazyPRM, PRM* or RRT-Connect and write the path", 20,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<PlanOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      sub.add_option("--planner", o->planner, "planner: " + joinNames(plannerNames()))
          ->capture_default_str();
      sub.add_option("--sampler", o->sampler,
                     "valid-state sampler: " + joinNames(samplerNames()) +
                         " (voxel samplers take settings: voxel:uniform=0.3,band=4)")
          ->capture_default_str();
      sub.add_option("--time-limit", o->time_limit_s,
                     timeLimitHelp("seconds for everything after loading (default: the cfg's "
                                   "[benchmark] time_limit, else 60)"));
      addSeedOption(sub, o->seed, "random seed");
      sub.add_option("--threads", o->threads, threadsHelp("sampling and edge-check threads"))
          ->capture_default_str();
      sub.add_option("--connect", o->connect,
                     "prm: try all k nearest neighbours ('all', as OMPL) or the nearest of each "
                     "component, the next only after a failed motion ('component')")
          ->capture_default_str();
      sub.add_option("--expand-every", o->expand_every,
                     "prm/prmstar: a roadmap-expansion batch (random bounce walks, as OMPL's "
                     "PRM) after every N sample batches; 0 = never (0..2^32 - 1)")
          ->capture_default_str();
      addRotationWeightOption(sub, o->rotation_weight);
      addSimplifyOption(sub, o->simplify);
      sub.add_option("--resolution", o->resolution,
                     "voxel samplers: grid cells along the bounds' longest axis (2..2048; "
                     "default: the sampler's own)");
      sub.add_option("--relaxation", o->relaxation,
                     "voxel samplers: medial relaxation factor k (0..26)");
      sub.add_option("--out", o->out, "write the path here (OMPL.app .path format)");
      sub.add_option("--html", o->html,
                     "write an offline HTML viewer: world, path, roadmap, samples, medial voxels");
      sub.add_option("--glb", o->glb, "write the same scene as glTF 2.0 binary (.glb)");
      sub.add_option("--ply", o->ply, "write the same scene as binary PLY");
      sub.add_option("--slices", o->slices,
                     "write distance-field slices through the start with the roadmap and path "
                     "projected onto them into this folder");
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer(voxelSettingsFooter() +
                 "\nExit status: 0 solved, 1 no solution within the time limit, 2 bad input.");
      return [o] { return runPlan(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
