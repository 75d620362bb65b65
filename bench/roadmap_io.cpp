// Roadmap files and queries (issue 7): save and load times and file size of a 100k-vertex
// roadmap (medians of several runs), and per-query latency on roadmaps built for the bundled
// OMPL.app problems (the cfg's own start/goal plus random valid pairs from a seeded Rng), with
// what the time goes to. Prints markdown tables (docs/benchmarks.md, "Roadmap files and
// queries").
//
//   voxprm_bench_roadmap_io [--runs 5] [--vertices 100000] [--queries 50] [--build-s 10]
//                           [--threads 2] [--revalidate-scale 0.1] [--problems Easy,cubicles,...]
//                           [--io-only]
//                           [--queries-only] [--dir /tmp]
//   voxprm_bench_roadmap_io --load a.vxr,b.vxr [--queries 200] [--threads 2] [--landmarks 8]
//
// --load queries saved roadmaps (each for the cfg stored in it) instead of growing them: the
// way to measure roadmaps of 10^5 and more vertices, built once by `voxprm roadmap build`.
// Per query: total, connect and graph search (A*, PlanStats::graph_search_s) times, median and
// p99, the graph search's share of all query time, and the roadmap path's length against the
// straight line (before shortcutting). --csv FILE appends one row per query.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "voxprm/core/rng.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"

namespace {

using namespace voxprm;

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

struct Args {
  int runs{5};
  std::size_t vertices{100000};
  int queries{50};
  double build_s{10.0};
  unsigned threads{2};
  double revalidate_scale{0.1};
  std::vector<std::string> problems{"Easy",      "cubicles",  "Twistycool",
                                    "Apartment", "alpha-1.5", "bugtrap"};
  bool io{true};
  bool query{true};
  std::vector<std::string> load;  // saved roadmaps to query instead of growing
  std::string csv;                // per-query rows written here when set
  unsigned landmarks{RoadmapPlanner::kDefaultLandmarks};
  std::filesystem::path dir{std::filesystem::temp_directory_path()};
};

double ms(double s) { return 1e3 * s; }

std::string fmt(double x, int digits = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

/// A 100k-vertex roadmap shaped like a PRM's: uniform poses in the problem's bounds, each joined
/// to its 5 nearest earlier vertices (OMPL's SE(3) metric; the PRM's own neighbours weight the
/// rotation by the robot's size, which changes which 5, not the roadmap's size or shape).
void syntheticRoadmap(const Problem& pb, std::size_t n, std::vector<Pose>& poses,
                      std::vector<RoadmapEdge>& edges) {
  Rng rng(1);
  const Se3Space space(pb.bounds);
  Se3NearestNeighbors nn(space);
  poses.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    poses[v] = Pose{rng.inBox(pb.bounds), rng.rotation()};
    for (const Neighbor& m : nn.nearest(poses[v], 5))
      edges.push_back({m.index, static_cast<std::uint32_t>(v), EdgeState::kValid});
    nn.add(poses[v]);
  }
}

void ioBenchmark(const Args& a) {
  const Problem pb = loadProblem(kData / "Easy.cfg");
  RoadmapOptions o;
  o.threads = a.threads;
  ProblemRoadmap roadmap(pb, o);  // the voxel sampler's map at its default resolution
  std::vector<Pose> poses;
  std::vector<RoadmapEdge> edges;
  syntheticRoadmap(pb, a.vertices, poses, edges);
  roadmap.planner().restore(poses, edges, a.vertices, 0);
  // The graph search's landmark distances are saved with the roadmap (computed once here; a
  // save computes them only when the roadmap has none for some vertex).
  Stopwatch landmarks_w;
  roadmap.planner().completeLandmarks();
  const double landmarks_s = landmarks_w.seconds();
  const auto file = a.dir / "voxprm_bench_roadmap.vxr";
  const auto bare = a.dir / "voxprm_bench_roadmap_nomap.vxr";
  RoadmapFile without_map = roadmap.contents();
  without_map.voxel_map.reset();

  std::vector<double> save_s, save_bare_s, read_s, read_bare_s, restore_s, load_s;
  for (int r = 0; r < a.runs; ++r) {
    Stopwatch w;
    roadmap.save(file);
    save_s.push_back(w.seconds());
    w.reset();
    writeRoadmapFile(bare, without_map);
    save_bare_s.push_back(w.seconds());
    w.reset();
    RoadmapFile c = readRoadmapFile(file);
    read_s.push_back(w.seconds());
    w.reset();
    (void)readRoadmapFile(bare);
    read_bare_s.push_back(w.seconds());
    w.reset();
    roadmap.planner().restore(c.poses, c.edges, c.samples_drawn, c.queries_run);
    if (!roadmap.planner().adoptLandmarks(c.landmark_count, std::move(c.landmark_distances)))
      std::abort();
    restore_s.push_back(w.seconds());
    w.reset();
    const auto loaded = ProblemRoadmap::load(file, pb, a.threads);
    load_s.push_back(w.seconds());
    if (loaded->planner().roadmap().edgeCount() != edges.size()) std::abort();
  }
  const auto size = std::filesystem::file_size(file), size_bare = std::filesystem::file_size(bare);
  const VoxelMap& map = *roadmap.sampler().voxel_map;
  std::cout << "### Save and load: " << a.vertices << " vertices, " << edges.size()
            << " edges (Easy's bounds; medians of " << a.runs << " runs, " << a.dir.string() << "; "
            << roadmap.planner().landmarks() << " landmarks computed once in "
            << fmt(ms(landmarks_s)) << " ms)\n\n"
            << "| file | size | save (ms) | read + check (ms) | roadmap + k-d tree (ms) | "
               "load for the problem (ms) |\n|---|---|---|---|---|---|\n";
  std::cout << "| roadmap + voxel map " << map.grid().dimsString() << " | "
            << fmt(static_cast<double>(size) / 1e6) << " MB | " << fmt(ms(quantile(save_s, 0.5)))
            << " | " << fmt(ms(quantile(read_s, 0.5))) << " | " << fmt(ms(quantile(restore_s, 0.5)))
            << " | " << fmt(ms(quantile(load_s, 0.5))) << " |\n";
  std::cout << "| roadmap only | " << fmt(static_cast<double>(size_bare) / 1e6) << " MB | "
            << fmt(ms(quantile(save_bare_s, 0.5))) << " | " << fmt(ms(quantile(read_bare_s, 0.5)))
            << " | " << fmt(ms(quantile(restore_s, 0.5))) << " | - |\n\n";
  std::filesystem::remove(file);
  std::filesystem::remove(bare);
}

Pose randomValid(const CollisionChecker& checker, Rng& rng) {
  for (;;) {
    const Pose x{rng.inBox(checker.space().bounds()), rng.rotation()};
    if (checker.isValid(x)) return x;
  }
}

/// One row of the query latency table: `queries` random valid pairs (Rng(1)) and the cfg's own
/// start/goal, answered on `planner` as it stands.
void queryRow(const Args& a, const std::string& name, const Problem& pb,
              const CollisionChecker& checker, RoadmapPlanner& planner) {
  Rng rng(1);
  std::vector<std::pair<Pose, Pose>> queries{{pb.start, pb.goal}};
  for (int i = 0; i < a.queries; ++i) {
    const Pose s = randomValid(checker, rng);
    queries.push_back({s, randomValid(checker, rng)});
  }
  const std::size_t vertices = planner.roadmap().vertexCount();
  const std::size_t edges = planner.roadmap().edgeCount();
  const std::size_t components = planner.componentCount();
  std::vector<double> all, solved, connect, graph, rest, reval, states, detour, searches;
  double total_ms = 0, graph_ms = 0, cfg_ms = 0;
  bool cfg_solved = false;
  const Se3Space& space = checker.space();
  std::ofstream csv;
  if (!a.csv.empty()) {
    const bool fresh = !std::filesystem::exists(a.csv);
    csv.open(a.csv, std::ios::app);
    if (fresh)
      csv << "roadmap,query,status,total_ms,connect_ms,search_ms,graph_search_ms,searches,"
             "rejected_paths,roadmap_path_length,path_length,straight_line,path_states,"
             "state_checks,fcl_calls,revalidation_ms\n";
  }
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& [s, g] = queries[i];
    const QueryResult r = planner.query(s, g, Deadline(10.0));
    if (csv.is_open())
      csv << name << "," << i << "," << toString(r.status) << "," << ms(r.stats.total_s) << ","
          << ms(r.stats.connect_s) << "," << ms(r.stats.search_s) << ","
          << ms(r.stats.search.graph_search_s) << "," << r.stats.search.queries << ","
          << r.stats.search.rejected_paths << "," << r.stats.search.roadmap_path_length << ","
          << r.stats.path_length << "," << space.distance(s, g) << "," << r.path.size() << ","
          << r.stats.search.checks.state_checks << "," << r.stats.search.checks.fcl_calls << ",";
    if (csv.is_open() && r.solved()) {
      Stopwatch w;
      (void)invalidSegments(checker, r.path, planner.config().revalidate_scale, a.threads);
      csv << ms(w.seconds());
    }
    if (csv.is_open()) csv << "\n";
    all.push_back(ms(r.stats.total_s));
    connect.push_back(ms(r.stats.connect_s));
    total_ms += ms(r.stats.total_s);
    graph_ms += ms(r.stats.search.graph_search_s);
    if (i == 0) {
      cfg_ms = ms(r.stats.total_s);
      cfg_solved = r.solved();
    }
    if (!r.solved()) continue;
    solved.push_back(ms(r.stats.total_s));
    graph.push_back(ms(r.stats.search.graph_search_s));
    searches.push_back(static_cast<double>(r.stats.search.queries));
    // The final fine check of the path returned, measured apart; the rest of the search is the
    // shortcut (and rejected candidates' checks).
    Stopwatch w;
    (void)invalidSegments(checker, r.path, planner.config().revalidate_scale, a.threads);
    reval.push_back(ms(w.seconds()));
    rest.push_back(std::max(0.0, ms(r.stats.search_s) - reval.back() - graph.back()));
    states.push_back(static_cast<double>(r.path.size()));
    const double straight = space.distance(s, g);
    if (straight > 0) detour.push_back(r.stats.search.roadmap_path_length / straight);
  }
  auto q = [](const std::vector<double>& v, double at, int digits = 2) {
    return v.empty() ? std::string("-") : fmt(quantile(v, at), digits);
  };
  std::cout << "| " << name << " | " << vertices << " | " << edges << " | " << components << " | "
            << solved.size() << " / " << queries.size() << " | " << q(all, 0.5) << " / "
            << q(all, 0.99) << " | " << q(solved, 0.5) << " / " << q(solved, 0.99) << " | "
            << q(connect, 0.5) << " | " << q(graph, 0.5) << " / " << q(graph, 0.99) << " | "
            << fmt(total_ms > 0 ? 100.0 * graph_ms / total_ms : 0.0, 0) << " % | " << q(rest, 0.5)
            << " | " << q(reval, 0.5) << " | " << q(searches, 0.5, 0) << " | " << q(detour, 0.5)
            << " / " << q(detour, 0.9) << " | " << q(states, 0.5, 0) << " | " << fmt(cfg_ms, 2)
            << (cfg_solved ? "" : " (unsolved)") << " |\n"
            << std::flush;
}

void tableHead() {
  std::cout << "| problem | vertices | edges | components | solved | all: median / p99 (ms) | "
               "solved: median / p99 (ms) | connect (ms) | graph search: median / p99 (ms) | "
               "graph search share of all | shortcut (ms) | re-validation (ms) | searches | "
               "roadmap path / straight line: median / p90 | path states | cfg query (ms) |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

void queryBenchmark(const Args& a) {
  std::cout << "### Query latency (" << a.queries
            << " random valid start/goal pairs + the cfg's own, seed 1; roadmaps grown for "
            << fmt(a.build_s, 0) << " s with the voxel sampler, PRM, " << a.threads
            << " threads, re-validation scale " << a.revalidate_scale << ")\n\n";
  tableHead();
  for (const std::string& name : a.problems) {
    const Problem pb = loadProblem(kData / (name + ".cfg"));
    RoadmapOptions o;
    o.threads = a.threads;
    o.revalidate_scale = a.revalidate_scale;
    ProblemRoadmap roadmap(pb, o);
    PlanStats grow;
    roadmap.planner().growFor(Deadline(a.build_s), grow);
    roadmap.planner().setLandmarks(a.landmarks);
    roadmap.planner().prepareQueries();
    queryRow(a, name, pb, roadmap.checker(), roadmap.planner());
  }
  std::cout << "\n";
}

/// Query latency on saved roadmaps (`voxprm roadmap build ... --out file.vxr`), each loaded for
/// the cfg stored in it.
void loadedBenchmark(const Args& a) {
  std::cout << "### Query latency on saved roadmaps (" << a.queries
            << " random valid start/goal pairs + the cfg's own, seed 1; " << a.threads
            << " threads)\n\n";
  tableHead();
  for (const std::string& file : a.load) {
    Stopwatch w;
    RoadmapFile contents = readRoadmapFile(file);
    const Problem pb = loadProblem(contents.cfg_path);
    ProblemRoadmap roadmap(pb, std::move(contents), file, a.threads);
    const double load_s = w.seconds();
    w.reset();
    roadmap.planner().setLandmarks(a.landmarks);
    roadmap.planner().prepareQueries();
    std::cerr << file << ": loaded in " << fmt(load_s, 2) << " s, " << a.landmarks
              << " landmarks in " << fmt(w.seconds(), 2) << " s\n";
    queryRow(a, pb.name + " (" + std::filesystem::path(file).filename().string() + ")", pb,
             roadmap.checker(), roadmap.planner());
  }
  std::cout << "\n";
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << k << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--runs")
      a.runs = std::stoi(value());
    else if (k == "--vertices")
      a.vertices = std::stoul(value());
    else if (k == "--queries")
      a.queries = std::stoi(value());
    else if (k == "--build-s")
      a.build_s = std::stod(value());
    else if (k == "--threads")
      a.threads = static_cast<unsigned>(std::stoul(value()));
    else if (k == "--revalidate-scale")
      a.revalidate_scale = std::stod(value());
    else if (k == "--problems")
      a.problems = split(value());
    else if (k == "--io-only")
      a.query = false;
    else if (k == "--queries-only")
      a.io = false;
    else if (k == "--landmarks")
      a.landmarks = static_cast<unsigned>(std::stoul(value()));
    else if (k == "--csv")
      a.csv = value();
    else if (k == "--load")
      a.load = split(value());
    else if (k == "--dir")
      a.dir = value();
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  if (!a.load.empty()) {
    loadedBenchmark(a);
    return 0;
  }
  if (a.io) ioBenchmark(a);
  if (a.query) queryBenchmark(a);
  return 0;
}
