#include "core/path/rrt.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <utility>

// Determinism with OMPL 1.5. og::RRT::solve draws random numbers in exactly three places: its
// own rng_ (goal-bias coin), the state sampler's rng_ (uniform samples) and the goal's
// sampleGoal. All three are given local seeds derived from RrtProblem::seed below. The default
// nearest-neighbour structure (GNAT) picks random pivots, so the tree uses
// NearestNeighborsLinear (a plain first-minimum scan). Termination is by an iteration counter,
// never by time, and OMPL's path simplifier (random shortcuts) is replaced by a greedy one.
// What remains shared between threads is OMPL's global seed generator (mutex-guarded; the seeds
// it hands to default-constructed RNGs are overwritten before use), the SelfConfig cache
// (mutex-guarded; RRT only reads the range we set) and the console (mutex-guarded, silenced).

namespace apfplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// SplitMix64 (Steele, Lea, Flood 2014): decorrelated 32-bit seeds for the three generators
/// from the one 64-bit problem seed (std::mt19937 only reads 32 bits of its seed).
std::uint32_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + (stream + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z >> 32);
}

enum SeedStream : std::uint64_t { kPlannerStream = 0, kSamplerStream = 1, kGoalStream = 2 };

struct SlBounds {
  double s_lo, s_hi, l_lo, l_hi;  // [m]
};

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// The goal region s >= goal_s of the (s, L) space; distanceGoal is the shortfall in s, so
/// RRT's approximate solution is the tree node of largest s.
class StationGoal : public ob::GoalSampleableRegion {
 public:
  StationGoal(const ob::SpaceInformationPtr& si, double goal_s, double s_hi, double big_l_lo,
              double big_l_hi, std::uint32_t seed)
      : ob::GoalSampleableRegion(si),
        goal_s_(goal_s),
        s_hi_(s_hi),
        big_l_lo_(big_l_lo),
        big_l_hi_(big_l_hi),
        rng_(seed) {}

  double distanceGoal(const ob::State* st) const override {
    return std::max(0.0, goal_s_ - station(st));
  }

  // GoalRegion's test is distanceGoal < threshold (> 0): the region is closed, s >= goal_s.
  bool isSatisfied(const ob::State* st) const override { return station(st) >= goal_s_; }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    if (distance != nullptr) *distance = distanceGoal(st);
    return isSatisfied(st);
  }

  void sampleGoal(ob::State* st) const override {
    auto* values = st->as<ob::RealVectorStateSpace::StateType>()->values;
    values[0] = rng_.uniformReal(goal_s_, s_hi_);
    values[1] = rng_.uniformReal(big_l_lo_, big_l_hi_);
  }

  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }

 private:
  static double station(const ob::State* st) {
    return st->as<ob::RealVectorStateSpace::StateType>()->values[0];
  }

  double goal_s_, s_hi_, big_l_lo_, big_l_hi_;
  mutable ompl::RNG rng_;  // sampleGoal is const in OMPL's interface
};

class SeededRrt : public og::RRT {
 public:
  SeededRrt(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRT(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
  int tree_size() const { return nn_ ? static_cast<int>(nn_->size()) : 0; }
};

void silence_ompl() {
  static const bool silenced = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    return true;
  }();
  (void)silenced;
}

bool finite(double v) { return std::isfinite(v); }

/// True when a and b and the points between them at most resolution_m apart are free (a
/// itself is taken as checked).
bool segment_free(const RrtProblem& problem, Vec2 a, Vec2 b, double resolution_m) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution_m)));
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const Vec2 p = k == steps ? b : Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    if (!problem.is_free(p.x, p.y)) return false;
  }
  return true;
}

/// Deterministic greedy shortcut: from each kept point, jump to the farthest later point of a
/// run of directly reachable ones (stopping at the first blocked chord, so the cost stays near
/// linear in the path length). Keeps the first and the last point.
std::vector<Vec2> shortcut(const RrtProblem& problem, const std::vector<Vec2>& path,
                           double resolution_m) {
  if (path.size() <= 2) return path;
  std::vector<Vec2> kept{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && segment_free(problem, path[i], path[j + 1], resolution_m)) ++j;
    kept.push_back(path[j]);
    i = j;
  }
  return kept;
}

// The (s, L) plane OMPL plans in, with its seeded sampler, the validity checker and the
// checking resolution.
std::shared_ptr<ob::SpaceInformation> space_information(const RrtProblem& problem,
                                                        const SlBounds& box, double l_scale,
                                                        double resolution_m) {
  // OMPL plans in (s, L) with L = l * l_scale: its Euclidean metric (the nearest-node choice
  // and the extension length `range`) then weighs lateral offsets l_scale times more than
  // progress along s.
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.s_lo);
  bounds.setHigh(0, box.s_hi);
  bounds.setLow(1, box.l_lo * l_scale);
  bounds.setHigh(1, box.l_hi * l_scale);
  space->setBounds(bounds);
  const std::uint32_t sampler_seed = derive_seed(problem.seed, kSamplerStream);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&problem, l_scale](const ob::State* st) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>()->values;
    return problem.is_free(v[0], v[1] / l_scale);
  });
  // A step of length d in (s, L) is at most d / min(1, l_scale) long in (s, l).
  const double step_scaled = resolution_m * std::min(1.0, l_scale);
  si->setStateValidityCheckingResolution(
      std::clamp(step_scaled / space->getMaximumExtent(), 1e-9, 0.5));
  si->setup();
  return si;
}

}  // namespace

RrtResult plan_rrt(const RrtProblem& problem) {
  RrtResult result;
  result.path = {problem.start};
  const Vec2 start = problem.start;
  if (!problem.is_free || !finite(start.x) || !finite(start.y) || !finite(problem.goal_s) ||
      !finite(problem.s_min) || !finite(problem.s_max) || !finite(problem.l_min) ||
      !finite(problem.l_max) || problem.s_min > problem.s_max || problem.l_min > problem.l_max) {
    return result;
  }
  if (!problem.is_free(start.x, start.y)) return result;
  if (start.x >= problem.goal_s) {
    result.solved = true;
    return result;
  }

  const RrtParams& params = problem.params;
  const double resolution_m = problem.motion_resolution > 1e-3 && finite(problem.motion_resolution)
                                  ? problem.motion_resolution
                                  : 1e-3;
  const double l_scale = params.l_scale > 0.0 && finite(params.l_scale) ? params.l_scale : 1.0;
  const double range = params.range > 0.0 && finite(params.range) ? params.range : 1.0;
  const double goal_bias = finite(params.goal_bias) ? std::clamp(params.goal_bias, 0.0, 1.0) : 0.0;
  // The ego may sit just outside the sampling bounds (OMPL rejects a start out of bounds), and
  // the goal region must lie inside them.
  const SlBounds box{std::min(problem.s_min, start.x),
                     std::max({problem.s_max, problem.goal_s, start.x}),
                     std::min(problem.l_min, start.y), std::max(problem.l_max, start.y)};

  silence_ompl();
  try {
    const auto si = space_information(problem, box, l_scale, resolution_m);
    const auto& space = si->getStateSpace();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start_state(space);
    start_state[0] = start.x;
    start_state[1] = start.y * l_scale;
    pdef->addStartState(start_state);
    pdef->setGoal(std::make_shared<StationGoal>(si, problem.goal_s, box.s_hi, box.l_lo * l_scale,
                                                box.l_hi * l_scale,
                                                derive_seed(problem.seed, kGoalStream)));

    SeededRrt planner(si, derive_seed(problem.seed, kPlannerStream));
    planner.setRange(range);
    planner.setGoalBias(goal_bias);
    planner.setProblemDefinition(pdef);
    planner.setup();

    int iterations = 0;
    const int max_iterations = std::max(0, params.max_iterations);
    const ob::PlannerTerminationCondition out_of_iterations([&iterations, max_iterations] {
      if (iterations >= max_iterations) return true;
      ++iterations;
      return false;
    });
    const ob::PlannerStatus status = planner.solve(out_of_iterations);
    result.iterations = iterations;
    result.tree_size = planner.tree_size();

    const auto* found = pdef->hasSolution()
                            ? dynamic_cast<const og::PathGeometric*>(pdef->getSolutionPath().get())
                            : nullptr;
    if (found == nullptr || found->getStateCount() == 0) return result;
    std::vector<Vec2> path{start};  // exactly the caller's start, not L / l_scale of it
    for (std::size_t i = 1; i < found->getStateCount(); ++i) {
      const auto* v = found->getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
      path.push_back({v[0], v[1] / l_scale});
    }
    result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
    result.path = shortcut(problem, path, resolution_m);
  } catch (const std::exception&) {
    // OMPL reports set-up errors by exception; the caller gets the unsolved start-only result.
    result.solved = false;
    result.path = {start};
  }
  return result;
}

}  // namespace apfplan
