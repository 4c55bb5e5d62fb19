// paper_vs_ours: the paper's statements of Section 4, each decided from the evidence
// (paper_tables.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/experiment/paper_evidence.h"
#include "core/experiment/paper_tables.h"

namespace apfplan {

namespace {

using namespace paper_evidence;

}  // namespace

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kYes:
      return "yes";
    case Verdict::kNo:
      return "no";
    case Verdict::kNoDifference:
      return "no difference measured";
    case Verdict::kNoData:
      return "no data";
  }
  return "?";
}

namespace {

// ---- paper_vs_ours: one function per statement of the paper's Section 4. Each takes the
// evidence and decides from it alone: "no data" when a run, an obstacle's passing window or
// the timed repeats it needs are missing; "yes" only from numbers it printed in `ours`.

const std::string kStatic = "paper_static", kDynamic = "paper_dynamic";
const std::vector<std::string> kBaselines = {"traditional", "dp", "rrt"};
const std::string kLost =
    "the paper's Tables 1 and 3 (sizes, positions, speeds) are lost; ours are in the scenario "
    "files";

const RunMetrics* run_of(const PaperEvidence& e, const std::string& scenario,
                         const std::string& guide, const std::string& sampling = "adaptive") {
  return find_run(e.runs, scenario, guide, sampling);
}

// The obstacle's clearance in the adaptive run, when the ego passed it.
const ClearanceMetrics* passed(const PaperEvidence& e, const std::string& scenario,
                               const std::string& guide, const std::string& id) {
  const ClearanceMetrics* c = find_obstacle(run_of(e, scenario, guide), id);
  return c && c->passing_steps > 0 ? c : nullptr;
}

bool in_band(const PaperEvidence& e, const ClearanceMetrics& c) {
  return c.gap_min >= e.gap_min && c.gap_max <= e.gap_max;
}

PaperComparison no_data(PaperComparison c, const std::string& missing) {
  c.verdict = Verdict::kNoData;
  c.ours = "no data: " + missing;
  return c;
}

PaperComparison decided(PaperComparison c, std::string ours, Verdict verdict) {
  c.ours = std::move(ours);
  c.verdict = verdict;
  return c;
}

Verdict verdict_of(bool holds) { return holds ? Verdict::kYes : Verdict::kNo; }

// A statement's fixed text: what it compares, the paper's number and why ours may differ;
// ours and the verdict are its function's to decide (decided, no_data).
PaperComparison statement(std::string id, std::string result, std::string paper,
                          std::string reason) {
  return {.id = std::move(id),
          .result = std::move(result),
          .paper = std::move(paper),
          .ours = {},
          .reason = std::move(reason),
          .difference = {}};
}

double max_of(const std::vector<const ClearanceMetrics*>& cs, double ClearanceMetrics::*field) {
  double out = -std::numeric_limits<double>::infinity();
  for (const ClearanceMetrics* c : cs) out = std::max(out, c->*field);
  return out;
}

double min_of(const std::vector<const ClearanceMetrics*>& cs, double ClearanceMetrics::*field) {
  double out = std::numeric_limits<double>::infinity();
  for (const ClearanceMetrics* c : cs) out = std::min(out, c->*field);
  return out;
}

// Who passed obstacle `id`: the improved APF (nullptr when it did not, or when a baseline run
// is missing) and the baselines that did.
struct Passers {
  const ClearanceMetrics* apf = nullptr;
  std::vector<const ClearanceMetrics*> baselines;
};

Passers passers(const PaperEvidence& e, const std::string& scenario, const std::string& id) {
  const ClearanceMetrics* apf = passed(e, scenario, "apf", id);
  if (!apf) return {};
  Passers p;
  for (const std::string& v : kBaselines) {
    if (!run_of(e, scenario, v)) return {};
    if (const ClearanceMetrics* c = passed(e, scenario, v, id)) p.baselines.push_back(c);
  }
  p.apf = apf;
  return p;
}

// The baselines' gap range, "0.45-0.74 m"; "none passed" when none did.
std::string gap_range_text(const std::vector<const ClearanceMetrics*>& cs) {
  if (cs.empty()) return "none passed";
  return fixed(min_of(cs, &ClearanceMetrics::gap_min), 2) + "-" +
         fixed(max_of(cs, &ClearanceMetrics::gap_max), 2) + " m";
}

// A gap range the paper states [m].
struct PaperRange {
  double lo = 0.0, hi = 0.0;
  std::string text() const { return fixed(lo, 2) + "-" + fixed(hi, 2) + " m"; }
};

// Where a gap range lies against the band [gap_min, gap_max]: each end below, inside or above.
std::string band_position(const PaperEvidence& e, double lo, double hi) {
  const auto where = [&](double g) { return g < e.gap_min ? 0 : g <= e.gap_max ? 1 : 2; };
  const int a = where(lo), b = where(hi);
  if (a == b)
    return a == 0   ? "entirely below the band"
           : a == 1 ? "inside the band"
                    : "entirely above the band";
  if (a == 0 && b == 1) return "from below the band into it";
  if (a == 1 && b == 2) return "from inside the band to above it";
  return "across the band";
}

// "improved APF: ours 1.03-1.04 m and the paper's 0.88-0.91 m do not overlap"; empty when they do.
std::string overlap_note(const std::string& who, double lo, double hi, const PaperRange& paper) {
  if (hi >= paper.lo && lo <= paper.hi) return {};
  return who + (who.empty() ? "" : ": ") + "ours " + fixed(lo, 2) + "-" + fixed(hi, 2) +
         " m and the paper's " + paper.text() + " do not overlap";
}

std::string joined(const std::string& a, const std::string& b) {
  return a.empty() ? b : b.empty() ? a : a + "; " + b;
}

PaperComparison static_offset(const PaperEvidence& e, const std::string& id, double paper_apf,
                              double paper_other) {
  PaperComparison c = statement(
      "static_offset_" + id, "static: max lateral offset passing " + id + ", improved APF (others)",
      fixed(paper_apf, 2) + " m (others < " + fixed(paper_other, 2) + " m)",
      "the offset follows from our lane width (3.5 m) and obstacle positions; " + kLost);
  const Passers p = passers(e, kStatic, id);
  if (!p.apf || p.baselines.empty()) return no_data(c, "improved APF and a baseline passing " + id);
  const double others_max = max_of(p.baselines, &ClearanceMetrics::max_lateral_offset);
  return decided(
      std::move(c),
      fixed(p.apf->max_lateral_offset, 2) + " m (others <= " + fixed(others_max, 2) + " m)",
      verdict_of(p.apf->max_lateral_offset > others_max));
}

PaperComparison static_offset_obs_1(const PaperEvidence& e) {
  return static_offset(e, "obs_1", 3.48, 3.40);
}
PaperComparison static_offset_obs_2(const PaperEvidence& e) {
  return static_offset(e, "obs_2", 3.62, 3.50);
}

PaperComparison static_gap_obs_1_apf(const PaperEvidence& e) {
  const PaperRange paper{0.89, 1.06};
  PaperComparison c = statement(
      "static_gap_obs_1_apf", "static: lateral gap to obs_1, improved APF",
      paper.text() + " (inside 0.87-1.25)",
      "the gap is set by the field constants (apf.k_rep, apf.k_att) and our obstacle positions");
  const ClearanceMetrics* a = passed(e, kStatic, "apf", "obs_1");
  if (!a) return no_data(c, "improved APF passing obs_1");
  const bool inside = in_band(e, *a);
  c.difference = overlap_note("", a->gap_min, a->gap_max, paper);
  return decided(std::move(c),
                 range(a) + " m" + (inside ? " (inside the band)" : " (not entirely inside)"),
                 verdict_of(inside));
}

PaperComparison static_gap_obs_1_traditional_dp(const PaperEvidence& e) {
  PaperComparison c = statement(
      "static_gap_obs_1_traditional_dp", "static: lateral gap to obs_1, traditional / DP",
      "entirely below 0.87 m",
      "the corridor midline and the DP path keep what our corridor buffer and DP weights allow");
  const ClearanceMetrics* t = passed(e, kStatic, "traditional", "obs_1");
  const ClearanceMetrics* d = passed(e, kStatic, "dp", "obs_1");
  if (!t || !d) return no_data(c, "traditional and DP passing obs_1");
  const bool below = t->gap_max < e.gap_min && d->gap_max < e.gap_min;
  return decided(std::move(c),
                 "max " + fixed(t->gap_max, 2) + " m / " + fixed(d->gap_max, 2) + " m" +
                     (below ? " (entirely below)" : ""),
                 verdict_of(below));
}

// The paper's RRT range starts below the band and ends inside it (0.75 < 0.87 <= 0.93): ours
// agrees when it lies the same way.
PaperComparison static_gap_obs_1_rrt(const PaperEvidence& e) {
  const PaperRange paper{0.75, 0.93};
  PaperComparison c = statement(
      "static_gap_obs_1_rrt", "static: lateral gap to obs_1, RRT",
      paper.text() + " (" + band_position(e, paper.lo, paper.hi) + ")",
      "RRT is random; ours is seeded (simulation.seed) and its tree path is clamped into the "
      "corridor");
  const ClearanceMetrics* r = passed(e, kStatic, "rrt", "obs_1");
  if (!r) return no_data(c, "RRT passing obs_1");
  const std::string ours = band_position(e, r->gap_min, r->gap_max);
  c.difference = overlap_note("", r->gap_min, r->gap_max, paper);
  return decided(std::move(c), range(r) + " m (" + ours + ")",
                 verdict_of(ours == band_position(e, paper.lo, paper.hi)));
}

// The notes of a row "improved APF / others": where either of our ranges misses the paper's.
std::string overlap_notes(const Passers& p, const PaperRange& apf, const PaperRange& others) {
  std::string note = overlap_note("improved APF", p.apf->gap_min, p.apf->gap_max, apf);
  if (!p.baselines.empty()) {
    note = joined(note, overlap_note("others", min_of(p.baselines, &ClearanceMetrics::gap_min),
                                     max_of(p.baselines, &ClearanceMetrics::gap_max), others));
  }
  return note;
}

PaperComparison static_gap_obs_2(const PaperEvidence& e) {
  const PaperRange apf{0.88, 0.91}, others{0.45, 0.74};
  PaperComparison c =
      statement("static_gap_obs_2", "static: lateral gap to obs_2, improved APF / others",
                apf.text() + " / " + others.text(), kLost);
  const Passers p = passers(e, kStatic, "obs_2");
  if (!p.apf || p.baselines.empty()) return no_data(c, "improved APF and a baseline passing obs_2");
  c.difference = overlap_notes(p, apf, others);
  return decided(std::move(c), range(p.apf) + " m / " + gap_range_text(p.baselines),
                 verdict_of(in_band(e, *p.apf) &&
                            max_of(p.baselines, &ClearanceMetrics::gap_max) < e.gap_min));
}

PaperComparison static_heading(const PaperEvidence& e) {
  PaperComparison c =
      statement("static_heading", "static: heading",
                "improved APF smooth; traditional largest swings; DP and RRT oscillate",
                "the yaw-rate RMS also grows with how far a guide moves out: a wider berth costs "
                "heading change");
  for (const std::string& v : kGuides) {
    if (!run_of(e, kStatic, v)) return no_data(c, "the " + guide_title(v) + " run");
  }
  int fewest_changes = std::numeric_limits<int>::max();
  std::string smoothest;
  double trad_rms = 0.0, max_other = 0.0;
  for (const std::string& v : kGuides) {
    const SmoothnessMetrics& s = run_of(e, kStatic, v)->smoothness;
    c.ours += (c.ours.empty() ? "" : "; ") + guide_title(v) + " RMS " + fixed(s.yaw_rate_rms, 3) +
              " rad/s, " + std::to_string(s.yaw_rate_sign_changes) + " sign changes";
    if (s.yaw_rate_sign_changes < fewest_changes) {
      fewest_changes = s.yaw_rate_sign_changes;
      smoothest = v;
    }
    if (v == "traditional") {
      trad_rms = s.yaw_rate_rms;
    } else {
      max_other = std::max(max_other, s.yaw_rate_rms);
    }
  }
  // Smooth: the fewest yaw-rate sign changes (a tie goes to the guide listed first, so the
  // APF must have strictly fewer than traditional, DP and RRT); largest swings: the largest RMS.
  c.verdict = verdict_of(smoothest == "apf" && trad_rms >= max_other);
  return c;
}

PaperComparison dynamic_behaviour(const PaperEvidence& e) {
  PaperComparison c = statement(
      "dynamic_behaviour", "dynamic: behaviour (improved APF)",
      "slows for obs_3, slows for obs_4/obs_5, overtakes obs_6",
      "our obs_4 comes from behind in the left lane and passes the ego, which keeps its lane; " +
          kLost);
  const RunMetrics* a = run_of(e, kDynamic, "apf");
  const ClearanceMetrics* p3 = find_obstacle(a, "obs_3");
  const ClearanceMetrics* p5 = find_obstacle(a, "obs_5");
  const ClearanceMetrics* p6 = find_obstacle(a, "obs_6");
  if (!a || !p3 || !p5 || !p6) return no_data(c, "the improved-APF run with obs_3, obs_5, obs_6");
  // Slowed: the least speed while it is 0-30 m ahead below 90 % of the target speed.
  auto slowed = [&](const ClearanceMetrics* o) {
    return std::isfinite(o->ego_speed_min_near) && o->ego_speed_min_near < 0.9 * a->target_speed;
  };
  return decided(std::move(c),
                 "min speed near obs_3 " + fixed(p3->ego_speed_min_near, 2) + " m/s, near obs_5 " +
                     fixed(p5->ego_speed_min_near, 2) + " m/s; obs_6 " +
                     (p6->overtaken ? "overtaken" : "not overtaken") + "; collisions " +
                     std::to_string(a->collision_steps),
                 verdict_of(slowed(p3) && slowed(p5) && p6->overtaken && a->collision_steps == 0));
}

PaperComparison dynamic_gap_obs_6(const PaperEvidence& e) {
  const PaperRange apf{0.88, 0.95}, others{0.52, 0.92};
  PaperComparison c =
      statement("dynamic_gap_obs_6", "dynamic: lateral gap to obs_6, improved APF / others",
                apf.text() + " / " + others.text(), kLost);
  const Passers p = passers(e, kDynamic, "obs_6");
  if (!p.apf) return no_data(c, "improved APF passing obs_6 and the baseline runs");
  c.difference = overlap_notes(p, apf, others);
  return decided(std::move(c), range(p.apf) + " m / " + gap_range_text(p.baselines),
                 verdict_of(in_band(e, *p.apf)));
}

PaperComparison dynamic_gains(const PaperEvidence& e) {
  PaperComparison c = statement(
      "dynamic_gains", "dynamic: mean lateral gap gain of improved APF over traditional, DP, RRT",
      "+53.78 %, +41.86 %, +18.06 % (conclusion: +58.69 % over traditional)",
      "the gains depend on the baselines' gaps, i.e. on our corridor buffer and weights; " + kLost);
  const RunMetrics* a = run_of(e, kDynamic, "apf");
  if (!a) return no_data(c, "the improved-APF run");
  bool all_positive = true;
  for (const std::string& base : kBaselines) {
    const RunMetrics* b = run_of(e, kDynamic, base);
    if (!b) return no_data(c, "the " + guide_title(base) + " run");
    const double ma = pooled_mean_gap(*a, *b, true), mb = pooled_mean_gap(*a, *b, false);
    const double g = (ma - mb) / mb;
    if (!std::isfinite(g))
      return no_data(c, "an obstacle passed by both improved APF and " + guide_title(base));
    all_positive = all_positive && g > 0.0;
    c.ours += (c.ours.empty() ? "" : ", ") + signed_percent(g);
  }
  c.verdict = verdict_of(all_positive);
  return c;
}

// A timing statement that the uniform / adaptive ratio is at least the paper's: "no data"
// without enough repeats, "no difference measured" inside the margin of 1, "yes" when the
// paper's ratio lies within reach of ours (median + margin) and adaptive is measurably faster.
Verdict ratio_verdict(const TimeRatio& r) {
  if (!r.enough()) return Verdict::kNoData;
  if (!r.measured()) return Verdict::kNoDifference;
  return verdict_of(r.median > 1.0 && r.high() >= kPaperTimeRatio);
}

std::string repeats_text(const TimeRatio& r) {
  return std::to_string(r.repeats) + " repeats, one job";
}

PaperComparison planning_time(const PaperEvidence& e) {
  PaperComparison c = statement(
      "planning_time", "planning time per cycle, APF adaptive / conventional sampling",
      "every cycle < 100 ms / mean 365.7 ms (uniform/adaptive >= " + fixed(kPaperTimeRatio, 2) +
          "x)",
      "on the calibrated grid (sampling.ds = 20 m, 4 stations) the DP path is a few per cent of a "
      "cycle, so sampling cannot move the cycle time; the sampling-density row measures it on a "
      "dense grid. Ours is C++ on a sparse interior-point QP; the paper ran MATLAB/Simulink");
  c.timed = true;
  std::vector<std::vector<double>> adaptive, uniform;
  double adaptive_max = 0.0, uniform_mean = 0.0;
  for (const std::string& s : {kStatic, kDynamic}) {
    const RepeatedTiming* a = find_timing(e.timing, s, "apf", "adaptive");
    const RepeatedTiming* u = find_timing(e.timing, s, "apf", "uniform");
    if (!a || !u || a->repeats.size() < static_cast<std::size_t>(kMinTimingRepeats)) {
      return no_data(c, "timed repeats of the improved-APF runs (reproduce --timing-repeats)");
    }
    adaptive.push_back(a->values(&TimingRepeat::plan_median));
    uniform.push_back(u->values(&TimingRepeat::plan_median));
    adaptive_max = std::max(adaptive_max, a->median(&TimingRepeat::plan_max));
    uniform_mean += 0.5 * u->median(&TimingRepeat::plan_mean);
  }
  const TimeRatio r =
      time_ratio(sum_by_repeat(uniform), sum_by_repeat(adaptive), e.time_margin_min);
  return decided(std::move(c),
                 "max " + fixed(adaptive_max, 2) + " ms / mean " + fixed(uniform_mean, 2) +
                     " ms; uniform/adaptive " + format_ratio(r) + " (cycle medians, " +
                     repeats_text(r) + ")",
                 ratio_verdict(r));
}

PaperComparison time_reduction(const PaperEvidence& e) {
  PaperComparison c = statement(
      "time_reduction", "computation time reduction claimed",
      "23.89 % (derived in the text from 249.15 m vs 201.42 m of progress)",
      "we measure the time itself; the paper derives it from distances, which measure progress, "
      "not time; on the calibrated grid the DP path is a few per cent of a cycle");
  c.timed = true;
  const RepeatedTiming* a = find_timing(e.timing, kStatic, "apf", "adaptive");
  const RepeatedTiming* u = find_timing(e.timing, kStatic, "apf", "uniform");
  const TimeRatio r = a && u ? time_ratio(u->values(&TimingRepeat::plan_median),
                                          a->values(&TimingRepeat::plan_median), e.time_margin_min)
                             : TimeRatio{};
  if (!r.enough())
    return no_data(c, "timed repeats of the static improved-APF runs (reproduce --timing-repeats)");
  const double red = 1.0 - 1.0 / r.median;  // (uniform - adaptive) / uniform
  const RunMetrics* ra = run_of(e, kStatic, "apf");
  const RunMetrics* rt = run_of(e, kStatic, "traditional");
  const double progress_gain = ra && rt ? (ra->progress - rt->progress) / rt->progress : kNaN;
  // The statement: adaptive sampling reduces the computation time.
  return decided(
      std::move(c),
      "plan time (static, APF): " + (red < 0.0 ? percent(-red) + " more" : percent(red) + " less") +
          " with adaptive sampling (uniform/adaptive " + format_ratio(r) + ", " + repeats_text(r) +
          "); progress APF vs traditional: " + signed_percent(progress_gain),
      !r.measured() ? Verdict::kNoDifference : verdict_of(r.median > 1.0));
}

PaperComparison dense_planning_time(const PaperEvidence& e) {
  PaperComparison c = statement(
      "dense_planning_time",
      "planning time per cycle on a dense grid (" + e.density_grid +
          "), uniform / adaptive sampling",
      "365.7 ms / < 100 ms (>= " + fixed(kPaperTimeRatio, 2) + "x)",
      "adaptive sampling thins the DP path's grid, but the field, the ST graph, the guide line "
      "and both QPs cost the same with either sampling; see the sampling-density table");
  c.timed = true;
  const DensityPair p = density_pair(e.density, {kStatic, kDynamic});
  const TimeRatio cycle =
      p.complete ? time_ratio(p.plan_u, p.plan_a, e.time_margin_min) : TimeRatio{};
  if (!cycle.enough())
    return no_data(c, "the sampling-density experiment (reproduce --timing-repeats)");
  const TimeRatio dp = time_ratio(p.dp_u, p.dp_a, e.time_margin_min);
  const TimeRatio dp_path = time_ratio(p.dp_path_u, p.dp_path_a, e.time_margin_min);
  return decided(std::move(c),
                 "cycle " + fixed(median_value(p.plan_u), 2) + " ms / " +
                     fixed(median_value(p.plan_a), 2) + " ms: " + format_ratio(cycle) +
                     "; DP path " + format_ratio(dp_path) + ", DP stages " + format_ratio(dp) +
                     " (cycle medians, " + repeats_text(cycle) + ")",
                 ratio_verdict(cycle));
}

// Issue 14: does the improved APF keep the band where nobody tuned it? Decided from the held-out
// suite's aggregates against the thresholds of paper_tables.h.
PaperComparison generalisation(const PaperEvidence& e) {
  PaperComparison c;
  c.id = "generalisation";
  c.suite = true;
  c.result =
      "the APF gap stays inside the band on scenarios nobody tuned for (the held-out test suite)";
  c.paper = "0.87-1.25 m at obs_1, obs_2, obs_6 (two hand-made scenarios)";
  const auto find = [&](const std::string& guide,
                        const std::string& group) -> const GroupAggregate* {
    for (const GroupAggregate& g : e.generalisation) {
      if (g.guide == guide && g.group == group) return &g;
    }
    return nullptr;
  };
  const GroupAggregate* a = find("apf", "all");
  if (!a || a->counted_steps == 0) {
    return no_data(c,
                   "the improved APF on a held-out suite with counted passes (reproduce --suite)");
  }
  const auto pct = [](double share) { return fixed(100.0 * share, 1) + " %"; };
  bool groups_ok = true;
  std::string groups;
  for (const GroupAggregate& g : e.generalisation) {
    if (g.guide != "apf" || g.group == "all" || g.counted_steps == 0) continue;
    groups_ok = groups_ok && g.in_band_share() >= kGeneralisationInBandPerGroup;
    groups += (groups.empty() ? "" : ", ") + g.group + " " + pct(g.in_band_share());
  }
  std::string baselines;
  for (const std::string& v : kBaselines) {
    if (const GroupAggregate* b = find(v, "all"); b && b->counted_steps > 0) {
      baselines += (baselines.empty() ? "" : ", ") + v + " " + pct(b->in_band_share());
    }
  }
  const bool slope_ok = a->fit.n >= 2 && std::isfinite(a->fit.slope) &&
                        std::abs(a->fit.slope) <= kGeneralisationSlopeMax;
  c.ours = "suite " + e.generalisation_suite + "; improved APF: " + pct(a->in_band_share()) +
           " of " + std::to_string(a->counted_steps) + " counted passing steps in band (below " +
           pct(a->below_share()) + ", above " + pct(a->above_share()) + "); by group " + groups +
           "; steps below e - 0.05 m " + std::to_string(a->below_5cm) +
           "; slope of gap vs lane-centre gap " +
           (a->fit.n >= 2 ? fixed(a->fit.slope, 3) : std::string("-")) + "; baselines " +
           (baselines.empty() ? "none" : baselines);
  c.reason = "needs >= " + pct(kGeneralisationInBand) +
             " in band, >= " + pct(kGeneralisationInBandPerGroup) +
             " per obstacle group, no step below e - 0.05 m, "
             "|slope| <= " +
             fixed(kGeneralisationSlopeMax, 2);
  c.verdict = verdict_of(a->in_band_share() >= kGeneralisationInBand && groups_ok &&
                         a->below_5cm == 0 && slope_ok);
  return c;
}

using ComparisonRow = PaperComparison (*)(const PaperEvidence&);

// The table's rows, in order. A new statement is one function above and one line here.
constexpr ComparisonRow kComparisonRows[] = {
    static_offset_obs_1,  static_offset_obs_2,
    static_gap_obs_1_apf, static_gap_obs_1_traditional_dp,
    static_gap_obs_1_rrt, static_gap_obs_2,
    static_heading,       dynamic_behaviour,
    dynamic_gap_obs_6,    dynamic_gains,
    planning_time,        time_reduction,
    dense_planning_time,  generalisation,
};

}  // namespace

std::vector<PaperComparison> paper_comparisons(const PaperEvidence& evidence) {
  std::vector<PaperComparison> out;
  for (const ComparisonRow row : kComparisonRows) out.push_back(row(evidence));
  return out;
}

Table paper_vs_ours_table(const PaperEvidence& evidence) {
  const std::vector<PaperComparison> rows = paper_comparisons(evidence);
  int counts[4] = {0, 0, 0, 0};
  for (const PaperComparison& c : rows) ++counts[static_cast<int>(c.verdict)];
  Table t;
  t.title = "The paper's numbers beside ours";
  t.note =
      "Paper: Gao et al. 2026, Section 4. Ours: this reproduction. "
      "'agrees': yes when the paper's statement holds for our numbers, no when it does not, "
      "'no difference measured' for a time difference inside the margin of the repeats, "
      "'no data' when the runs or repeats it needs are missing. 'decided from': the "
      "closed-loop runs, the timed replays, or the held-out test suite's evaluation. Of " +
      std::to_string(rows.size()) + " statements: " + std::to_string(counts[0]) + " yes, " +
      std::to_string(counts[1]) + " no, " + std::to_string(counts[2]) +
      " no difference measured, " + std::to_string(counts[3]) + " no data.";
  t.columns = {"result", "paper", "ours", "agrees", "decided from", "why they differ"};
  for (const PaperComparison& c : rows) {
    t.rows.push_back({c.result, c.paper, c.ours, std::string(to_string(c.verdict)),
                      c.timed   ? "timing"
                      : c.suite ? "test suite"
                                : "runs",
                      joined(c.difference, c.verdict == Verdict::kYes ? "" : c.reason)});
  }
  return t;
}

}  // namespace apfplan
