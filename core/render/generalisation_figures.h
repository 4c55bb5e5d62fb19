#pragma once

// The two figures of `apfplan evaluate` (issue 14), from plain series:
//   generalisation_gap_distribution.png      per guide, the histogram of the lateral gap
//       over the counted passing steps, the band [e(v), gap_max] shaded, with the shares in
//       band / below / above (each step against its own e_k, as in the table)
//   generalisation_gap_vs_lane_centre_gap.png  per guide, each counted pass's mean gap
//       against its lane-centre gap, the OLS line, the band shaded and the line gap =
//       lane-centre gap for reference

#include <string>
#include <vector>

#include "core/eval/passes.h"
#include "core/render/figure.h"
#include "core/render/paper_figures.h"

namespace apfplan::render {

/// The counted passing steps of one guide.
struct GuideGapSteps {
  std::string guide;                    ///< folder name ("apf", "dp-uniform")
  std::vector<double> gap_m, margin_m;  ///< per step: the lateral gap and e_k
};

Figure gap_distribution_figure(const std::string& suite, const std::vector<GuideGapSteps>& runs,
                               double gap_max_m, const RenderOptions& options);

/// The counted passes of one guide that have a lane-centre gap.
struct GuideGapPoints {
  std::string guide;
  std::vector<double> lane_centre_gap_m, mean_gap_m;
  LineFit fit;
};

/// margin_lo_m .. gap_max_m is shaded as the band (the lowest e_k of the suite's steps; the
/// band's lower edge moves with the ego speed).
Figure gap_vs_lane_centre_figure(const std::string& suite,
                                 const std::vector<GuideGapPoints>& guides, double margin_lo_m,
                                 double gap_max_m, const RenderOptions& options);

}  // namespace apfplan::render
