#pragma once

#include <string>
#include <vector>

#include "core/eval/metrics.h"
#include "core/eval/tables.h"

namespace apfplan {

/// The tables of `apfplan reproduce`, computed from the runs' metrics (adaptive and uniform
/// sampling of every variant on the paper scenarios). Nothing in them is typed in except the
/// paper's own numbers in paper_vs_ours, which stand beside ours.

/// Table 2 analogue: per obstacle and variant (adaptive sampling), gap range, mean, share in
/// the safe band, max lateral offset, collisions.
Table paper_clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max);
/// Heading smoothness and nuPlan comfort per scenario and variant (adaptive sampling).
Table paper_smoothness_table(const std::vector<RunMetrics>& runs);
/// Adaptive vs uniform sampling per scenario and variant: samples kept, plan time, DP time,
/// and the reductions in percent.
Table paper_timing_table(const std::vector<RunMetrics>& runs);
/// Mean-gap gain of apf over each baseline, (mean_apf - mean_base) / mean_base, per scenario:
/// per obstacle and over all obstacles that both passed.
Table paper_gains_table(const std::vector<RunMetrics>& runs);
/// Every number of PAPER.md "Experiments" beside ours, with a one-line reason where they
/// differ.
Table paper_vs_ours_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max);

/// The display name of a variant ("improved APF" for apf).
std::string variant_title(const std::string& variant);

}  // namespace apfplan
