#include "app/cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/args.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/commonroad/importer.h"
#include "core/params/registry.h"

namespace apfplan::cli {

Result<Scenario> load_with_overrides(const std::string& path,
                                     const std::vector<std::string>& overrides,
                                     const std::string& planning_problem, std::string* json_text) {
  std::vector<std::string> warnings;
  auto scenario = is_commonroad_path(path)
                      ? load_commonroad(path, planning_problem, &warnings, json_text)
                      : load_scenario(path);
  if (!scenario) return scenario.error();
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  if (json_text && !is_commonroad_path(path)) {
    auto text = read_file(path, kMaxScenarioBytes);
    if (!text) return text.error();
    *json_text = std::move(text).value();
  }
  if (Status st = apply_overrides(scenario->params, overrides); !st) return st.error();
  return scenario;
}

Result<std::vector<Guide>> parse_guides(const std::string& text) {
  if (text.empty() || text == "all") {
    return std::vector<Guide>(std::begin(kAllGuides), std::end(kAllGuides));
  }
  std::vector<Guide> out;
  for (const std::string& name : split_list(text)) {
    const auto kind = parse_guide(name);
    if (!kind) {
      return Error{"--guides: unknown guide '" + name +
                   "' (expected traditional, dp, rrt, apf or all)"};
    }
    out.push_back(*kind);
  }
  if (out.empty()) return Error{"--guides: empty list"};
  return out;
}

Result<std::vector<SamplingMode>> parse_sampling(const std::string& text) {
  if (text == "both") return std::vector<SamplingMode>{SamplingMode::kAdaptive, SamplingMode::kUniform};
  std::vector<SamplingMode> out;
  for (const std::string& name : split_list(text.empty() ? "adaptive" : text)) {
    if (name == "adaptive") {
      out.push_back(SamplingMode::kAdaptive);
    } else if (name == "uniform") {
      out.push_back(SamplingMode::kUniform);
    } else {
      return Error{"--sampling: unknown mode '" + name + "' (expected adaptive, uniform or both)"};
    }
  }
  if (out.empty()) return Error{"--sampling: empty list"};
  return out;
}

Result<double> parse_number(const std::string& option, const std::string& text) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v) || v < 0.0) {
    return Error{"--" + option + ": expected a non-negative number, got '" + text + "'"};
  }
  return v;
}

std::optional<int> jobs_option(const std::optional<std::string>& value, const std::string& command) {
  if (!value) return default_jobs();
  auto n = parse_number("jobs", *value);
  if (!n || *n < 1 || *n != std::floor(*n) || *n > 4096) {
    std::cerr << "apfplan " << command << ": --jobs: expected a positive integer, got '" << *value
              << "'\n";
    return std::nullopt;
  }
  return static_cast<int>(*n);
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const long long t = std::llround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", t / 60, t % 60);
  }
  return buf;
}

int report_interrupt(const std::string& command, const std::vector<RunOutcome>& outcomes) {
  const int sig = interrupt_signal();
  if (sig == 0) return 0;
  const auto done = std::count_if(outcomes.begin(), outcomes.end(),
                                  [](const RunOutcome& o) { return o.completed; });
  std::cerr << "apfplan " << command << ": interrupted by " << signal_name(sig) << " after " << done
            << " of " << outcomes.size()
            << " runs; the finished runs' folders are complete, no tables or manifest written\n";
  return interrupted_exit_code(sig);
}

Batch run_batch(const std::string& command, const std::vector<RunJob>& jobs, int threads,
                const std::filesystem::path& out,
                const std::function<void(const RunOutcome&, int done)>& print_progress) {
  install_interrupt_handlers();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  Batch batch;
  batch.outcomes = run_jobs(jobs, threads, out, [&](const RunOutcome& o, int done) {
    if (!tty) return;
    print_progress(o, done);
    if (static_cast<std::size_t>(done) == jobs.size()) std::fprintf(stderr, "\n");
  });
  batch.exit_code = report_interrupt(command, batch.outcomes);
  if (batch.exit_code != 0 && tty) std::fprintf(stderr, "\n");
  return batch;
}

}  // namespace apfplan::cli
