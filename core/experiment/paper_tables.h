#pragma once

#include <string>
#include <vector>

#include "core/eval/metrics.h"
#include "core/experiment/generalisation.h"
#include "core/experiment/tables.h"
#include "core/experiment/timing_study.h"

namespace apfplan {

/// The tables of `apfplan reproduce`, computed from the runs' metrics (adaptive and uniform
/// sampling of every guide on the paper scenarios). Nothing in them is typed in except the
/// paper's own numbers in paper_vs_ours, which stand beside ours.

/// Table 2 analogue: per obstacle and guide (adaptive sampling), gap range, mean, share in
/// the safe band, max lateral offset, collisions.
Table paper_clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max);
/// Heading smoothness and nuPlan comfort per scenario and guide (adaptive sampling).
Table paper_smoothness_table(const std::vector<RunMetrics>& runs);
/// Adaptive vs uniform sampling per scenario and guide: samples kept (from the runs), and
/// from the timed replays (`timing`, one job, repeated) plan time, DP path time, their
/// uniform / adaptive ratios with the margin of TimeRatio and whether a difference was
/// measured. Without timed replays of a pair its time cells are "-".
///
/// Column names say what is timed: every cell derived from a measured time sits in a column
/// whose name holds "[ms]" or "[x]" or ends with "(timed)" (the reproduction test skips those).
Table paper_timing_table(const std::vector<RunMetrics>& runs,
                         const std::vector<RepeatedTiming>& timing, double margin_floor);
/// The sampling-density experiment: the closed loop's planning inputs re-planned on a dense SL
/// and ST grid with adaptive and uniform sampling, per scenario and over both: kept samples,
/// DP stages (DP path + DP speed) and whole-cycle time, and the uniform / adaptive ratios
/// beside the paper's (365.7 ms / 100 ms = 3.66x). `grid` describes the dense grid.
Table paper_sampling_density_table(const std::vector<RepeatedTiming>& density,
                                   const std::string& grid, double margin_floor);
/// Mean-gap gain of apf over each baseline, (mean_apf - mean_base) / mean_base, per scenario:
/// per obstacle and over all obstacles that both passed.
Table paper_gains_table(const std::vector<RunMetrics>& runs);
/// What paper_vs_ours decides from.
struct PaperEvidence {
  std::vector<RunMetrics> runs;         ///< the closed-loop runs (guides x sampling x scenarios)
  std::vector<RepeatedTiming> timing;   ///< timed replays of the runs' inputs, one job
  std::vector<RepeatedTiming> density;  ///< the sampling-density experiment
  std::string density_grid;             ///< its grid, e.g. "SL 2 m x 0.25 m, ST 0.25 s x 0.0625 m"
  double gap_min = 0.87, gap_max = 1.25;  ///< the safe band [m] (safety.gap_min, gap_max)
  double time_margin_min = 0.1;           ///< eval.time_margin_min
  /// The generalisation table of a held-out suite (apfplan evaluate's aggregates, adaptive
  /// sampling) and what it was: e.g. "test (seed 14002, 300 scenarios)"; empty when no suite ran.
  std::vector<GroupAggregate> generalisation;
  std::string generalisation_suite;
};

/// The generalisation statement's thresholds (issue 14, "What must be shown"): the improved
/// APF keeps at least kGeneralisationInBand of the counted passing steps in band, at least
/// kGeneralisationInBandPerGroup for every obstacle group with counted passes, no step below
/// e(v) - 0.05 m, and the slope of its gap against the lane-centre gap within
/// +-kGeneralisationSlopeMax.
inline constexpr double kGeneralisationInBand = 0.90;
inline constexpr double kGeneralisationInBandPerGroup = 0.80;
inline constexpr double kGeneralisationSlopeMax = 0.15;

/// A row's verdict. kNoDifference: a timing statement whose difference lies inside the
/// margin of the repeats (TimeRatio); kNoData: a run, an obstacle's passing window or the
/// timed repeats the statement needs are missing.
enum class Verdict { kYes, kNo, kNoDifference, kNoData };
/// "yes", "no", "no difference measured", "no data".
std::string_view to_string(Verdict verdict);

/// One statement of the paper beside our numbers.
struct PaperComparison {
  std::string id;      ///< short stable name (tests), e.g. "static_gap_obs_1_apf"
  std::string result;  ///< what is compared
  std::string paper;   ///< the paper's number (typed in, from its Section 4)
  std::string ours;    ///< ours, computed
  bool timed = false;  ///< decided from the timed repeats (else from the runs)
  bool suite = false;  ///< decided from the held-out suite's evaluation (else from the runs)
  Verdict verdict = Verdict::kNoData;
  std::string reason;  ///< why they differ (shown unless the verdict is yes)
  /// Where our range and the paper's do not overlap, whatever the verdict (shown first).
  std::string difference;
};

/// Every statement of the paper's Section 4 that we compare, in table order; each row is one small
/// function of the evidence (paper_tables.cc), so a statement is added by adding a function.
std::vector<PaperComparison> paper_comparisons(const PaperEvidence& evidence);
/// The comparisons as a table, with a "decided from" column (runs | timing | test suite).
Table paper_vs_ours_table(const PaperEvidence& evidence);

/// The display name of a guide ("improved APF" for apf).
std::string guide_title(const std::string& guide);

}  // namespace apfplan
