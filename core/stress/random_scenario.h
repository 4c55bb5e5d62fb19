#pragma once

// Random apfplan.scenario/1 documents for `apfplan stress`: straight and curved roads (arcs and
// clothoids), 1-7 lanes of 2.8-4.0 m, ego and obstacle speeds 0-25 m/s, 0-8 obstacles of every
// kind and motion the loader accepts, and about one scenario in ten blocked (obstacles across
// every lane ahead, beyond the ego's braking distance). Obstacles do not touch the ego at t = 0,
// and one ahead in the ego's lane and slower than the ego starts beyond the distance the ego
// needs to brake down to its speed at 3 m/s^2; nothing else keeps them out of its way (they do
// not react to it). 15 % of the scenarios use kinematic-bicycle tracking; one whose ego starts
// or aims faster than the registry's road speed limit (speed_qp.v_max, 16.7 m/s) raises the
// limit. Each
// document is a pure function of (seed, index, attempt, duration): the draws come from
// std::mt19937_64, whose output the standard fixes, through our own mapping to numbers
// (std::uniform_*_distribution differ between standard libraries).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/scenario/scenario.h"

namespace apfplan::stress {

/// Uniform draws from std::mt19937_64 with a mapping that is the same everywhere.
class StressRng {
 public:
  explicit StressRng(std::uint64_t seed) : engine_(seed) {}

  /// [0, 1) from the top 53 bits of one engine output.
  double uniform01();
  /// [lo, hi).
  double uniform(double lo, double hi);
  /// An integer in [lo, hi], both included.
  int integer(int lo, int hi);
  /// true with probability p.
  bool chance(double p);

 private:
  std::mt19937_64 engine_;
};

/// `value` rounded to `decimals` (0-6) places, as the generators write numbers: the double
/// nearest the decimal, which the JSON writer prints in its short form (3.284).
double round_to(double value, int decimals);

/// The engine seed of scenario `index` of the set `seed`, attempt `attempt` (splitmix64 over
/// the three, so neighbouring indices and seeds give unrelated streams).
std::uint64_t derived_seed(std::uint64_t seed, int index, int attempt);

/// round_to(value, 3): a length or speed as the generators write it (to the millimetre).
double mm(double value);

/// What the generators' obstacle placement needs to know of the road and the ego.
struct RoadLayout {
  double lane_width = 3.5;
  int lanes_left = 0, lanes_right = 0;
  double road_length = 0.0;  ///< [m]
  double duration = 0.0;     ///< [s] simulation.duration
  double ego_s = 0.0, ego_l = 0.0, ego_length = 0.0, ego_width = 0.0, ego_speed = 0.0;

  double band_lo() const { return -lane_width * (0.5 + lanes_right); }
  double band_hi() const { return lane_width * (0.5 + lanes_left); }
  double lane_centre(int lane) const { return lane * lane_width; }  // lane in [-right, left]
};

/// "<prefix>_<seed>_<index, 4 digits or more>": a generated scenario's name and failure file
/// name ("stress" for the random scenarios, "passing" for the passing ones).
std::string scenario_name(std::uint64_t seed, int index, const char* prefix = "stress");

/// The document of scenario `index` of the set `seed`, drawn with derived_seed(seed, index,
/// attempt). The road is long enough for `duration_s` at the ego's higher of start and target
/// speed plus the planning horizon; simulation.duration is duration_s.
nlohmann::ordered_json random_scenario_json(std::uint64_t seed, int index, int attempt,
                                            double duration_s);

/// A generated scenario the loader accepted.
struct GeneratedScenario {
  std::string name;
  std::string document;  ///< the JSON text, as parse_scenario read it
  Scenario scenario;
  int attempt = 0;                      ///< the accepted attempt (0: the first)
  std::vector<std::string> rejections;  ///< why each earlier attempt was redrawn
  int inevitable = 0;  ///< of those, attempts the loader accepted but the brake test refused
};

/// Static obstacles standing across the whole band at one station, leaving no lateral gap as
/// wide as the ego: the road is closed. Footprints count with their heading (a car standing
/// across its lane spans its length).
bool is_blocked(const Scenario& scenario);

/// Attempts per scenario before the generator gives up (a generator bug).
inline constexpr int kMaxAttempts = 20;

/// Draws attempts 0, 1, ... of scenario `index` until parse_scenario accepts one whose start
/// passes the brake test (core/stress/brake_test.h: braking alone, after 1 s, avoids every
/// at-fault contact; an attempt that fails it is an inevitable collision, redrawn and counted in
/// `inevitable`); an Error (with the last rejection) when none of kMaxAttempts is accepted.
Result<GeneratedScenario> generate_scenario(std::uint64_t seed, int index, double duration_s);

/// A profile of the generator: the document of (seed, index, attempt, duration).
using ScenarioDraw = nlohmann::ordered_json (*)(std::uint64_t seed, int index, int attempt,
                                                double duration_s);
/// generate_scenario with another profile's draw, the scenario named `name` (its file name
/// `name`.json in errors); with brake_test false, only the loader decides (the passing suites:
/// their crossing obstacles are timed by the generator against the ego's own stop).
Result<GeneratedScenario> generate_scenario_with(ScenarioDraw draw, std::string name,
                                                 std::uint64_t seed, int index, double duration_s,
                                                 bool brake_test = false);

}  // namespace apfplan::stress
