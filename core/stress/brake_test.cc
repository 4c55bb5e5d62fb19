#include "core/stress/brake_test.h"

#include <algorithm>
#include <cmath>

#include "core/eval/safety_metrics.h"
#include "core/experiment/tables.h"
#include "core/geometry/frenet.h"
#include "core/sim/obstacle_motion.h"
#include "core/sim/obstacle_record.h"
#include "core/sim/simulator.h"

namespace apfplan::stress {

std::optional<std::string> brake_test_failure(const Scenario& scenario, double reaction_s) {
  const Params& params = scenario.params;
  const ReferenceLine& line = scenario.reference_line;
  const double dt = params.simulation.dt;
  const double a_e = params.vehicle.a_emergency, jerk = params.vehicle.jerk_emergency;
  const int steps = static_cast<int>(std::lround(params.simulation.duration / dt));

  SimulationResult run;
  double s = scenario.ego.s, v = scenario.ego.speed, a = 0.0;
  const double l = scenario.ego.l;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    EgoRecord rec;
    rec.t = t;
    rec.s = s;
    rec.l = l;
    frenet_to_xy(line, s, l, rec.x, rec.y);
    rec.heading = line.at(s).heading;
    rec.speed = v;
    rec.accel = a;
    for (const ObstacleSpec& spec : scenario.obstacles) {
      ObstacleRecord ob = obstacle_record(spec, rec, scenario.ego, line);
      run.collisions += ob.present && ob.distance <= 0.0;
      run.obstacles.push_back(std::move(ob));
    }
    run.ego.push_back(rec);
    // Standing and one step beyond (the metrics' stopped test looks at two steps): no later
    // contact can be the ego's fault.
    if (v <= 0.0 && k > 0 && run.ego[run.ego.size() - 2].speed <= 0.0) break;
    if (t + 0.5 * dt >= reaction_s) a = std::max(a_e, a - jerk * dt);
    const double v_next = std::max(0.0, v + a * dt);
    s += 0.5 * (v + v_next) * dt;
    v = v_next;
  }
  if (run.collisions == 0) return std::nullopt;
  const SafetyMetrics safety = compute_safety_metrics(scenario, params, run);
  for (const CollisionEvent& c : safety.collisions) {
    if (c.at_fault) {
      return c.obstacle + " " + std::string(to_string(c.contact)) + " " + fixed(c.t_start, 1) +
             " s";
    }
  }
  return std::nullopt;
}

}  // namespace apfplan::stress
