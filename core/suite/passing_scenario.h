#pragma once

// The "passing" profile of the scenario generator (core/stress/random_scenario.h): scenarios in
// which the ego has to pass obstacles in its own lane, for the generalisation suites of issue
// 14 (`apfplan evaluate`, suite files). The same determinism rules as the stress generator:
// each document is a pure function of (seed, index, attempt, duration), drawn with StressRng
// from derived_seed(seed, index, attempt), and one the loader rejects is redrawn.
//
// The distribution:
// - Road: straight (40 %) or curved (60 %): arcs and clothoids with |curvature| <= 0.005 1/m
//   (radius >= 200 m), continuous curvature (arcs keep the curvature a clothoid reached) and
//   the heading within +-1.5 rad of the start. The ego lane is the rightmost (lanes_right 0)
//   with 1-2 lanes to its left, 3.25-3.75 m wide.
// - Ego: at s 10-20 m, l = 0, heading 0, 6-14 m/s with target speed = start speed, 4.4-5.0 x
//   1.75-1.95 m, ideal tracking.
// - 1-3 obstacles to pass in the ego lane (drawn 25 / 35 / 40 %; fewer when they do not
//   fit, see below): parked cars (30 %; vehicle, static, 4.2-5.0 x 1.75-1.95 m) and 10 m
//   trucks (20 %; 2.4-2.55 m wide, static or, half of them, lane_follow at 1.5 m/s to
//   min(4, 0.45 v_ego)) at lateral offsets -0.6..+0.6 m from the lane centre; cyclists (30 %;
//   bicycle, 1.6-1.9 x 0.55-0.7 m, lane_follow at 2 m/s to min(6, 0.6 v_ego) or, 30 % of
//   them, static) with their centre 0.4-0.8 m inside the right lane edge (l = -w/2 +
//   0.4..0.8); slow cars (20 %; vehicle, lane_follow at 0.25-0.5 v_ego, offsets -0.3..+0.3 m).
// - Spacing: with the ego at its start speed, the passing windows follow one another with at
//   least max(2 s, 20-35 m of ego travel) between them; the first starts at least 2 s in and
//   far enough ahead that the ego can brake at 3 m/s^2 to the obstacle's speed with 5 m to
//   spare; every window ends by 90 % of the duration (4 s earlier when a crossing follows).
//   An obstacle that does not fit is redrawn a few times, then left out, but the first always
//   stays (a parked car at the earliest start, when nothing else fits). Two obstacles whose
//   lateral extents overlap never come within 1 m of each other along the road during the run
//   (they do not see each other).
// - In 20 % of the scenarios also a crossing pedestrian (60 %; 1.0-1.6 m/s) or cyclist (3-5
//   m/s), constant_velocity at right angles to the road from 1-2 m beyond the band edge (from
//   the right 60 %), after the passes: it starts (start_time > 0) when the ego, at its start
//   speed, is still max(0.3 v + v^2 / (2 x 8 m/s^2) + 3..20 m, v x the crosser's time to
//   the ego lane) short of its path, so a stop at 8 m/s^2 after 0.3 s is possible, and the
//   ego reaches its path only after every passed moving obstacle has fallen far enough
//   behind that a 4 s wait leaves it 10 m behind; the last passes are left out when that is
//   beyond 90 % of the duration.
// Nothing touches the ego at t = 0 (everything starts ahead of it).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/result.h"
#include "core/stress/random_scenario.h"

namespace apfplan::stress {

/// "passing_<seed>_<index, 4 digits or more>".
std::string passing_scenario_name(std::uint64_t seed, int index);

/// The document of passing scenario `index` of the set `seed`, attempt `attempt`, with
/// simulation.duration = duration_s.
nlohmann::ordered_json passing_scenario_json(std::uint64_t seed, int index, int attempt,
                                             double duration_s);

/// As generate_scenario, for the passing profile.
Result<GeneratedScenario> generate_passing_scenario(std::uint64_t seed, int index,
                                                    double duration_s);

}  // namespace apfplan::stress
