#pragma once

// Small worlds for the path-stage tests: a straight two-lane road seen from the ego at s = 0.
#include <vector>

#include "core/field/potential_field.h"
#include "core/field/sampling_grid.h"
#include "core/params/registry.h"

namespace apfplan::testing {

inline PredictedObstacle parked_car(double s, double l, double length = 4.8, double width = 1.9) {
  PredictedObstacle ob;
  ob.id = "car";
  ob.length = length;
  ob.width = width;
  ob.mass = 1500.0;
  ob.s = s;
  ob.l = l;
  return ob;
}

struct World {
  Params params = default_params();
  double l_lb = -1.75, l_ub = 5.25;
  double speed = 9.72;
  std::vector<PredictedObstacle> obstacles;

  PotentialField field() const {
    return PotentialField(params.apf, l_lb, l_ub, FieldEgo{speed, 0.0, 1.9}, obstacles);
  }
  TimeMapping time() const { return TimeMapping{0.0, speed, params.st.horizon}; }
  SamplingGrid grid(const PotentialField& f, SamplingMode mode = SamplingMode::kAdaptive) const {
    SlGridSpec spec;
    spec.s0 = 0.0;
    spec.horizon = params.sampling.horizon;
    spec.ds = params.sampling.ds;
    spec.dl = params.sampling.dl;
    spec.u_max = params.sampling.u_max;
    spec.mode = mode;
    spec.time = time();
    return SamplingGrid::build(f, spec);
  }
  std::vector<double> qp_stations() const {
    std::vector<double> s;
    const int n = static_cast<int>(params.sampling.horizon / params.path_qp.ds + 0.5);
    for (int i = 0; i <= n; ++i) s.push_back(i * params.path_qp.ds);
    return s;
  }
};

}  // namespace apfplan::testing
