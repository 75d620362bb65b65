// voxprm's PRM as an ompl::base::Planner (OmplVoxelPrm): OMPL's planner contract, with and
// without meshes, and a run of OMPL's Benchmark beside RRTConnect.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/error.h"
#include "voxprm/ompl/ompl_adapter.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

/// A problem as an OMPL user has it: the space, a SpaceInformation whose validity checker is
/// voxprm's FCL checker on the meshes, start and goal states.
struct OmplProblem {
  TriangleMesh robot, world;
  Aabb bounds;
  Pose start, goal;
  std::unique_ptr<MeshChecker> checker;
  std::shared_ptr<ob::SE3StateSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;

  void wire() {
    checker = std::make_unique<MeshChecker>(robot, world, Se3Space(bounds));
    space = makeOmplSe3Space(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    const MeshChecker* c = checker.get();
    si->setStateValidityChecker([c](const ob::State* s) { return c->isValid(poseFromOmpl(s)); });
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE3StateSpace> s(space), g(space);
    poseToOmpl(start, s.get());
    poseToOmpl(goal, g.get());
    pdef->setStartAndGoalStates(s, g);
  }
  std::shared_ptr<OmplVoxelPrm> planner(bool with_meshes) const {
    auto p = with_meshes ? std::make_shared<OmplVoxelPrm>(si, world, robot)
                         : std::make_shared<OmplVoxelPrm>(si);
    p->setProblemDefinition(pdef);
    return p;
  }
};

OmplProblem easy() {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  OmplProblem o{pb.robot, pb.world, pb.bounds, pb.start, pb.goal, {}, {}, {}, {}};
  o.wire();
  return o;
}

// A 0.4 m thick wall across x = 5 of the [0, 10]^3 space with a square hole of side 2 around
// (y, z) = (5, 5); a cube robot of side 1; start and goal on either side.
OmplProblem narrowPassage() {
  OmplProblem o;
  o.robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  const double x0 = 4.8, x1 = 5.2, h0 = 4.0, h1 = 6.0;
  o.world.append(makeBox({x0, 0, 0}, {x1, h0, 10}));
  o.world.append(makeBox({x0, h1, 0}, {x1, 10, 10}));
  o.world.append(makeBox({x0, h0, 0}, {x1, h1, h0}));
  o.world.append(makeBox({x0, h0, h1}, {x1, h1, 10}));
  o.bounds = Aabb{Vec3::Zero(), Vec3::Constant(10)};
  o.start = Pose{Vec3(2, 2, 2), Quat::Identity()};
  o.goal = Pose{Vec3(8, 8, 8), Quat::Identity()};
  o.wire();
  return o;
}

/// The solution is exact, starts at `start`, ends at `goal`, and OMPL's own checker and motion
/// validator accept every state and motion of it.
void expectValidSolution(const OmplProblem& o, const ob::PlannerStatus& status, const Pose& goal) {
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  ASSERT_TRUE(o.pdef->hasExactSolution());
  auto* path = o.pdef->getSolutionPath()->as<og::PathGeometric>();
  ASSERT_GE(path->getStateCount(), 2u);
  EXPECT_EQ(poseFromOmpl(path->getState(0)).p, o.start.p);
  EXPECT_EQ(poseFromOmpl(path->getState(0)).q.coeffs(), o.start.q.coeffs());
  EXPECT_EQ(poseFromOmpl(path->getStates().back()).p, goal.p);
  EXPECT_EQ(poseFromOmpl(path->getStates().back()).q.coeffs(), goal.q.coeffs());
  EXPECT_TRUE(path->check());  // OMPL's validity checker and motion validator, every segment
  for (std::size_t i = 0; i < path->getStateCount(); ++i) {
    ASSERT_TRUE(o.si->isValid(path->getState(i))) << i;
    if (i > 0) {
      ASSERT_TRUE(o.si->checkMotion(path->getState(i - 1), path->getState(i))) << i;
    }
  }
}

TEST(OmplVoxelPrm, SolvesEasyWithTheMeshesAndClearsAndSolvesAgain) {
  const OmplProblem o = easy();
  auto p = o.planner(true);
  ASSERT_TRUE(p->params().setParam("resolution", "64"));
  ASSERT_TRUE(p->params().setParam("threads", "1"));
  p->setup();
  EXPECT_GT(p->voxelMapSeconds(), 0.0);
  EXPECT_EQ(p->getPlannerProgressProperties().count("voxel map build time REAL"), 1u);
  expectValidSolution(o, p->solve(60.0), o.goal);
  const double length = o.pdef->getSolutionPath()->length();

  // The roadmap as OMPL's PlannerData: each edge both ways, each a valid motion.
  ob::PlannerData data(o.si);
  p->getPlannerData(data);
  EXPECT_GT(p->roadmapVertexCount(), 0u);
  EXPECT_EQ(data.numVertices(), p->roadmapVertexCount());
  EXPECT_EQ(data.numEdges(), 2 * p->roadmapEdgeCount());
  std::vector<unsigned> out;
  for (unsigned v = 0; v < std::min(data.numVertices(), 50u); ++v) {
    ASSERT_TRUE(o.si->isValid(data.getVertex(v).getState()));
    data.getEdges(v, out);
    for (const unsigned w : out)
      ASSERT_TRUE(o.si->checkMotion(data.getVertex(v).getState(), data.getVertex(w).getState()));
  }

  // clear() empties the roadmap and restarts the random streams: the same path again.
  p->clear();
  EXPECT_EQ(p->roadmapVertexCount(), 0u);
  o.pdef->clearSolutionPaths();
  expectValidSolution(o, p->solve(60.0), o.goal);
  EXPECT_DOUBLE_EQ(o.pdef->getSolutionPath()->length(), length);
}

TEST(OmplVoxelPrm, WithoutMeshesPlansWithOmplsCheckerAlone) {
  const OmplProblem o = easy();
  auto p = o.planner(false);
  EXPECT_FALSE(p->hasMeshes());
  EXPECT_EQ(p->getSampler(), "uniform");
  p->setup();
  EXPECT_EQ(p->voxelMapSeconds(), 0.0);
  expectValidSolution(o, p->solve(60.0), o.goal);

  // The SpaceInformation's own valid-state sampler.
  ASSERT_TRUE(p->params().setParam("sampler", "ompl"));
  o.pdef->clearSolutionPaths();
  expectValidSolution(o, p->solve(60.0), o.goal);

  ASSERT_TRUE(p->params().setParam("sampler", "voxel"));
  EXPECT_THROW(p->setup(), InputError);
}

TEST(OmplVoxelPrm, GoalStatesSkipAnInvalidGoalAndReachAValidOne) {
  OmplProblem o = narrowPassage();
  auto goals = std::make_shared<ob::GoalStates>(o.si);
  ob::ScopedState<ob::SE3StateSpace> in_wall(o.space), free(o.space);
  poseToOmpl(Pose{Vec3(5, 1, 1), Quat::Identity()}, in_wall.get());
  poseToOmpl(o.goal, free.get());
  goals->addState(in_wall);
  goals->addState(free);
  o.pdef->setGoal(goals);
  auto p = o.planner(true);
  ASSERT_TRUE(p->params().setParam("resolution", "64"));
  expectValidSolution(o, p->solve(60.0), o.goal);
  // Through the hole: x crosses 5 only where |y - 5|, |z - 5| < 1.
  bool crossed = false;
  for (const ob::State* s : o.pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    crossed |= poseFromOmpl(s).p.x() > 5;
  EXPECT_TRUE(crossed);
}

struct AnyRegion : ob::GoalRegion {
  using GoalRegion::GoalRegion;
  double distanceGoal(const ob::State*) const override { return 1.0; }
};

TEST(OmplVoxelPrm, OtherGoalTypesAreUnrecognized) {
  OmplProblem o = narrowPassage();
  o.pdef->setGoal(std::make_shared<AnyRegion>(o.si));
  auto p = o.planner(false);
  EXPECT_EQ(p->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
  EXPECT_FALSE(o.pdef->hasSolution());
}

TEST(OmplVoxelPrm, ATerminationConditionBeforeAPathIsATimeoutNotAFalseSolution) {
  // The narrow passage with uniform samples: no path within a millisecond.
  const OmplProblem o = narrowPassage();
  auto p = o.planner(false);
  const ob::PlannerStatus status = p->solve(0.001);
  EXPECT_TRUE(status == ob::PlannerStatus::TIMEOUT ||
              status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
      << status.asString();
  EXPECT_FALSE(o.pdef->hasExactSolution());
  // A condition that holds from the start: nothing is solved, whatever the speed.
  const auto with_meshes = o.planner(true);
  ASSERT_TRUE(with_meshes->params().setParam("resolution", "64"));
  EXPECT_EQ(with_meshes->solve(ob::PlannerTerminationCondition([] { return true; })),
            ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(o.pdef->hasSolution());
}

/// OMPL's error messages while it lives (OMPL's log goes back to its default handler after).
class OmplErrors : public ompl::msg::OutputHandler {
 public:
  OmplErrors() : previous_(ompl::msg::getOutputHandler()) { ompl::msg::useOutputHandler(this); }
  ~OmplErrors() override { ompl::msg::useOutputHandler(previous_); }
  OmplErrors(const OmplErrors&) = delete;
  OmplErrors& operator=(const OmplErrors&) = delete;
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level == ompl::msg::LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;

 private:
  ompl::msg::OutputHandler* previous_;
};

TEST(OmplVoxelPrm, APathTheSpaceInformationRejectsIsNotReturned) {
  // The SpaceInformation checks a door in the hole that the planner's meshes do not have: the
  // meshes' only way runs through it, so the path voxprm finds is one OMPL's checker rejects.
  OmplProblem o = narrowPassage();
  const MeshChecker* c = o.checker.get();
  o.si->setStateValidityChecker([c](const ob::State* s) {
    const Pose x = poseFromOmpl(s);
    const bool in_door = std::abs(x.p.x() - 5.0) < 0.6 && std::abs(x.p.y() - 5.0) < 1.5 &&
                         std::abs(x.p.z() - 5.0) < 1.5;
    return !in_door && c->isValid(x);
  });
  o.si->setup();
  auto p = o.planner(true);
  ASSERT_TRUE(p->params().setParam("resolution", "64"));
  const OmplErrors log;
  EXPECT_EQ(p->solve(60.0), ob::PlannerStatus::ABORT);
  EXPECT_FALSE(o.pdef->hasSolution());
  ASSERT_EQ(log.errors.size(), 1u);
  // The first state or motion it rejects, by its number on the path.
  const std::regex message(
      "VoxelPRM: the SpaceInformation's (validity checker rejects state|motion validator rejects "
      "motion) [0-9]+ of the [0-9]+-state path that voxprm's checker on the world and robot "
      "meshes accepts: the meshes given to VoxelPRM are not what the SpaceInformation checks; "
      "no path returned");
  EXPECT_TRUE(std::regex_match(log.errors[0], message)) << log.errors[0];
  // Without the door the same planner returns its path.
  o.si->setStateValidityChecker([c](const ob::State* s) { return c->isValid(poseFromOmpl(s)); });
  o.si->setup();
  expectValidSolution(o, p->solve(60.0), o.goal);
}

TEST(OmplVoxelPrm, ParametersAreOmplParams) {
  const OmplProblem o = narrowPassage();
  auto p = o.planner(true);
  for (const char* name : {"seed", "threads", "variant", "sampler", "resolution", "relaxation"})
    EXPECT_TRUE(p->params().hasParam(name)) << name;
  EXPECT_EQ(p->getSampler(), "voxel");
  EXPECT_TRUE(p->params().setParam("seed", "42"));
  EXPECT_EQ(p->getSeed(), 42u);
  EXPECT_TRUE(p->params().setParam("variant", "lazyprm"));
  EXPECT_EQ(p->getVariant(), "lazyprm");
  EXPECT_TRUE(p->params().setParam("threads", "2"));
  EXPECT_EQ(p->getThreads(), 2u);
  EXPECT_TRUE(p->params().setParam("relaxation", "3"));
  EXPECT_EQ(p->getRelaxation(), 3);
  EXPECT_TRUE(p->params().setParam("resolution", "48"));
  std::string value;
  ASSERT_TRUE(p->params().getParam("resolution", value));
  EXPECT_EQ(value, "48");
  // Refused values leave the setting as it was.
  EXPECT_FALSE(p->params().setParam("variant", "magic"));
  EXPECT_EQ(p->getVariant(), "lazyprm");
  EXPECT_FALSE(p->params().setParam("resolution", "1"));
  EXPECT_EQ(p->getResolution(), 48);
  EXPECT_FALSE(p->params().setParam("threads", "100000"));
  EXPECT_EQ(p->getThreads(), 2u);
  // The settings are used: lazyprm with them solves the passage.
  expectValidSolution(o, p->solve(60.0), o.goal);
}

TEST(OmplVoxelPrm, RunsInOmplsBenchmarkBesideRrtConnect) {
  const OmplProblem o = easy();
  og::SimpleSetup ss(o.si);
  ob::ScopedState<ob::SE3StateSpace> start(o.space), goal(o.space);
  poseToOmpl(o.start, start.get());
  poseToOmpl(o.goal, goal.get());
  ss.setStartAndGoalStates(start, goal);
  ompl::tools::Benchmark bench(ss, "voxprm");
  auto voxel_prm = std::make_shared<OmplVoxelPrm>(ss.getSpaceInformation(), o.world, o.robot);
  ASSERT_TRUE(voxel_prm->params().setParam("resolution", "64"));
  bench.addPlanner(voxel_prm);
  bench.addPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ompl::tools::Benchmark::Request request(30.0, 4096.0, 2);
  request.displayProgress = false;
  request.saveConsoleOutput = false;  // else a .console file in the working directory
  bench.benchmark(request);

  const std::filesystem::path log =
      std::filesystem::temp_directory_path() /
      ("voxprm_ompl_bench_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       ".log");
  ASSERT_TRUE(bench.saveResultsToFile(log.string().c_str()));
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(log);
  const std::string s = text.str();
  EXPECT_NE(s.find("geometric_VoxelPRM"), std::string::npos) << s;
  EXPECT_NE(s.find("geometric_RRTConnect"), std::string::npos) << s;
  // Each planner's block: "<n> properties for each run", the n names, then "2 runs".
  std::size_t blocks = 0;
  std::istringstream lines(s);
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find(" properties for each run");
    if (at == std::string::npos || line.find("progress") != std::string::npos) continue;
    const int n = std::stoi(line.substr(0, at));
    for (int k = 0; k < n; ++k) std::getline(lines, line);
    std::getline(lines, line);
    EXPECT_EQ(line, "2 runs");
    ++blocks;
  }
  EXPECT_EQ(blocks, 2u) << s;
  const auto& exp = bench.getRecordedExperimentData();
  ASSERT_EQ(exp.planners.size(), 2u);
  for (const auto& planner : exp.planners) {
    ASSERT_EQ(planner.runs.size(), 2u) << planner.name;
    for (const auto& run : planner.runs) EXPECT_EQ(run.at("solved BOOLEAN"), "1") << planner.name;
  }
}

}  // namespace
}  // namespace voxprm
