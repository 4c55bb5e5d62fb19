// What `apfplan run` writes, checked against independent recomputations from its raw columns,
// and its independence of --jobs (issue "Batch evaluation").
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "../common/run_binary.h"
#include "core/common/csv.h"
#include "tests/common/workload.h"

namespace apfplan {
namespace {

using testing::kSourceDir;
using testing::run_apfplan;
using testing::slurp;
using testing::TempDir;

struct Corner {
  double x, y;
};

// A rectangle's corners, written out here rather than taken from core/geometry.
std::array<Corner, 4> corners(double cx, double cy, double heading, double length, double width) {
  const double c = std::cos(heading), s = std::sin(heading);
  std::array<Corner, 4> out{};
  const double sx[4] = {0.5, -0.5, -0.5, 0.5}, sy[4] = {0.5, 0.5, -0.5, -0.5};
  for (int i = 0; i < 4; ++i) {
    const double u = sx[i] * length, v = sy[i] * width;
    out[static_cast<std::size_t>(i)] = {cx + u * c - v * s, cy + u * s + v * c};
  }
  return out;
}

// Separating-axis test on the four edge normals.
bool rectangles_touch(const std::array<Corner, 4>& a, const std::array<Corner, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Corner p = (*poly)[static_cast<std::size_t>(i)],
                   q = (*poly)[static_cast<std::size_t>((i + 1) % 4)];
      const double nx = q.y - p.y, ny = p.x - q.x;
      double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
      for (const Corner& k : a) {
        a_lo = std::min(a_lo, k.x * nx + k.y * ny);
        a_hi = std::max(a_hi, k.x * nx + k.y * ny);
      }
      for (const Corner& k : b) {
        b_lo = std::min(b_lo, k.x * nx + k.y * ny);
        b_hi = std::max(b_hi, k.x * nx + k.y * ny);
      }
      if (a_hi < b_lo || b_hi < a_lo) return false;
    }
  }
  return true;
}

TEST(RunOutputs, GapsAndCollisionsMatchAnIndependentRecomputationFromTheRawColumns) {
  // paper_static's road is straight along x from the origin: s = x and l = y.
  const TempDir dir;
  const auto r =
      run_apfplan({"run", (kSourceDir / "scenarios/paper_static.json").string(), "--guides",
                   "traditional,apf", "--out", dir.path().string(), "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* guide : {"traditional", "apf"}) {
    const auto run = dir.path() / "paper_static" / guide;
    const CsvData ego = parse_csv(slurp(run / "ego.csv"));
    const CsvData obs = parse_csv(slurp(run / "obstacles.csv"));
    const auto ex = ego.numbers("x"), ey = ego.numbers("y"), eh = ego.numbers("heading"),
               et = ego.numbers("t");
    const auto ox = obs.numbers("x"), oy = obs.numbers("y"), oh = obs.numbers("heading"),
               ot = obs.numbers("t");
    const auto olen = obs.numbers("length"), owid = obs.numbers("width");
    const auto gap_col = obs.numbers("lateral_gap"), overlap_col = obs.numbers("overlap");
    const auto dist_col = obs.numbers("distance");
    const int id_col = obs.column("id");
    const double L = 4.8, W = 1.9;  // the ego of paper_static
    std::map<std::string, std::vector<double>> gaps;
    int collisions = 0;
    ASSERT_EQ(obs.rows.size() % ego.rows.size(), 0u);
    const std::size_t per_step = obs.rows.size() / ego.rows.size();
    for (std::size_t k = 0; k < obs.rows.size(); ++k) {
      const std::size_t i = k / per_step;
      ASSERT_NEAR(ot[k], et[i], 1e-9);
      const bool overlap = std::abs(ex[i] - ox[k]) <= 0.5 * (L + olen[k]);
      EXPECT_EQ(overlap, overlap_col[k] == 1.0) << "t=" << ot[k];
      if (overlap) {
        const double gap = std::abs(ey[i] - oy[k]) - 0.5 * (W + owid[k]);
        EXPECT_NEAR(gap, gap_col[k], 1e-6) << "t=" << ot[k];
        gaps[obs.rows[k][static_cast<std::size_t>(id_col)]].push_back(gap);
      } else {
        EXPECT_TRUE(std::isnan(gap_col[k]));
      }
      const bool touch = rectangles_touch(corners(ex[i], ey[i], eh[i], L, W),
                                          corners(ox[k], oy[k], oh[k], olen[k], owid[k]));
      EXPECT_EQ(touch, dist_col[k] <= 0.0) << "t=" << ot[k];
      collisions += touch;
    }
    const auto summary = nlohmann::json::parse(slurp(run / "summary.json"));
    EXPECT_EQ(summary["collision_steps"].get<int>(), collisions);
    for (const auto& o : summary["obstacles"]) {
      const auto& g = gaps[o["id"].get<std::string>()];
      ASSERT_FALSE(g.empty());
      double sum = 0, lo = 1e9, hi = -1e9;
      int in_band = 0;
      for (const double x : g) {
        sum += x;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        in_band += x >= 0.87 && x <= 1.25;
      }
      EXPECT_NEAR(o["gap_min_m"].get<double>(), lo, 1e-6);
      EXPECT_NEAR(o["gap_max_m"].get<double>(), hi, 1e-6);
      EXPECT_NEAR(o["gap_mean_m"].get<double>(), sum / g.size(), 1e-6);
      EXPECT_NEAR(o["in_band_share"].get<double>(), static_cast<double>(in_band) / g.size(), 1e-12);
      EXPECT_EQ(o["passing_steps"].get<int>(), static_cast<int>(g.size()));
    }
  }
}

// The CSV text with every *_ms column blanked: what must not depend on threads or load.
std::string without_timing(const std::string& text) {
  CsvData d = parse_csv(text);
  std::string out;
  for (const auto& row : d.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string& name = d.header[c];
      out += (name.size() > 3 && name.compare(name.size() - 3, 3, "_ms") == 0) ? "-" : row[c];
      out += ',';
    }
    out += '\n';
  }
  return out;
}

// summary.json without its timing fields (every key with the unit _ms: plan_ms_p95,
// stage_mean/dp_path_ms, ...), dumped again.
std::string summary_without_timing(const std::string& text) {
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& j) {
    if (!j.is_object()) return;
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      const bool timing = key.ends_with("_ms") || key.find("_ms_") != std::string::npos;
      if (timing) {
        it = j.erase(it);
      } else {
        strip(*it);
        ++it;
      }
    }
  };
  nlohmann::json j = nlohmann::json::parse(text);
  strip(j);
  return j.dump(1);
}

// Issue "Reliability", determinism: the same command twice, and --jobs 1 against --jobs 2,
// give byte-identical ego.csv, obstacles.csv and summary.json apart from the timing fields
// (under the sanitizers on the first 8 s of each run, tests/common/workload.h). Guaranteed for
// one binary on one machine; across compilers and CPUs only our own arithmetic is pinned
// (-ffp-contract=off, no fast-math: CMakeLists.txt), not the C library's transcendental
// functions or Eigen's SIMD kernels, so another machine may differ in the last bits
// (docs/reliability.md).
TEST(RunOutputs, ResultsAreByteIdenticalAcrossRepeatsAndJobCounts) {
  const TempDir one, two, again;
  std::vector<std::string> common = {"run",
                                     (kSourceDir / "scenarios/paper_dynamic.json").string(),
                                     (kSourceDir / "scenarios/s_curve.json").string(),
                                     "--guides",
                                     "rrt,apf",
                                     "--sampling",
                                     "adaptive,uniform"};
  if (testing::kInstrumented) common.insert(common.end(), {"--set", "simulation.duration=8"});
  auto a = common, b = common;
  a.insert(a.end(), {"--jobs", "1", "--out", one.path().string()});
  b.insert(b.end(), {"--jobs", "2", "--out", two.path().string()});
  auto c = b;
  c.back() = again.path().string();
  ASSERT_EQ(run_apfplan(a).exit_code, 0);
  ASSERT_EQ(run_apfplan(b).exit_code, 0);
  ASSERT_EQ(run_apfplan(c).exit_code, 0);
  for (const char* sc : {"paper_dynamic", "s_curve"}) {
    for (const char* v : {"rrt", "apf", "rrt-uniform", "apf-uniform"}) {
      for (const char* f : {"ego.csv", "obstacles.csv"}) {
        const auto p = std::filesystem::path(sc) / v / f;
        const std::string reference = without_timing(slurp(one.path() / p));
        EXPECT_EQ(without_timing(slurp(two.path() / p)), reference) << p;
        EXPECT_EQ(without_timing(slurp(again.path() / p)), reference) << p;
      }
      const auto p = std::filesystem::path(sc) / v / "summary.json";
      const std::string reference = summary_without_timing(slurp(one.path() / p));
      EXPECT_NE(reference.find("gap_min_m"), std::string::npos);  // not stripped to nothing
      EXPECT_EQ(summary_without_timing(slurp(two.path() / p)), reference) << p;
      EXPECT_EQ(summary_without_timing(slurp(again.path() / p)), reference) << p;
    }
  }
  // The manifest names what ran.
  const auto m = nlohmann::json::parse(slurp(two.path() / "manifest.json"));
  EXPECT_EQ(m["jobs"].get<int>(), 2);
  EXPECT_EQ(m["scenarios"].size(), 2u);
  EXPECT_EQ(m["runs"].size(), 8u);
  EXPECT_EQ(m["scenarios"][0]["sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(m["scenarios"][0]["params"].contains("apf"));
}

TEST(RunOutputs, BadInputLeavesNoOutputAndExitsTwo) {
  const TempDir dir;
  const auto out = dir.path() / "out";
  const auto r = run_apfplan({"run", (kSourceDir / "tests/bad_inputs/negative_width.json").string(),
                              "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto s = run_apfplan({"run", (kSourceDir / "scenarios/paper_static.json").string(), "--set",
                              "apf.d0=70", "--out", out.string()});
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("apf.d0"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(Csv, QuotesCellsAndHeadersWithCommasAndReadsThemBack) {
  CsvTable t({"plain", "comfort, all [%]", "quote \"q\""});
  t.add(1.5).add("a,b").add("say \"hi\"");
  t.end_row();
  const CsvData d = parse_csv(t.text());
  ASSERT_EQ(d.header.size(), 3u);
  EXPECT_EQ(d.header[1], "comfort, all [%]");
  EXPECT_EQ(d.header[2], "quote \"q\"");
  ASSERT_EQ(d.rows.size(), 1u);
  EXPECT_EQ(d.rows[0][1], "a,b");
  EXPECT_EQ(d.rows[0][2], "say \"hi\"");
  EXPECT_EQ(d.numbers("plain")[0], 1.5);
}

}  // namespace
}  // namespace apfplan
