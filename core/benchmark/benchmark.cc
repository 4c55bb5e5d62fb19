#include "core/benchmark/benchmark.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

#include "core/common/interrupt.h"
#include "core/commonroad/importer.h"
#include "core/commonroad/solution.h"
#include "core/experiment/batch.h"
#include "core/experiment/run_files.h"
#include "core/params/registry.h"
#include "core/stress/finite_check.h"

namespace apfplan::benchmark {

namespace fs = std::filesystem;

namespace {

Status add_folder(const fs::path& dir, bool recursive, std::vector<std::string>& out) {
  std::error_code ec;
  auto add = [&](const fs::directory_entry& e) {
    if (e.is_regular_file(ec) && is_commonroad_path(e.path())) {
      out.push_back(e.path().lexically_normal().string());
    }
  };
  if (recursive) {
    for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      add(*it);
  } else {
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) add(*it);
  }
  if (ec) return Error{dir.string() + ": cannot list the folder: " + ec.message()};
  return Status::Ok();
}

Status check_stems(const std::vector<std::string>& files) {
  std::map<std::string, const std::string*> by_stem;
  for (const std::string& f : files) {
    const auto [it, fresh] = by_stem.emplace(fs::path(f).stem().string(), &f);
    if (!fresh) {
      return Error{f + ": same stem as " + *it->second +
                   " (each file's runs go to runs/<stem>/; give only one of them)"};
    }
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<std::string>> collect_files(const std::vector<std::string>& inputs,
                                               bool recursive) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    const fs::file_status st = fs::status(input, ec);
    if (fs::is_directory(st)) {
      if (Status s = add_folder(input, recursive, files); !s) return s.error();
    } else if (!fs::exists(st)) {
      return Error{input + ": no such file or folder"};
    } else if (!is_commonroad_path(input)) {
      return Error{input + ": not a CommonRoad file (expected a name ending in .xml, or a folder)"};
    } else {
      files.push_back(fs::path(input).lexically_normal().string());
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  if (files.empty()) {
    return Error{"no CommonRoad file (*.xml) in the inputs" +
                 std::string(recursive ? ""
                                       : " (folders are not searched below their top level "
                                         "without --recursive)")};
  }
  if (Status s = check_stems(files); !s) return s.error();
  return files;
}

std::vector<std::string> shard_files(const std::vector<std::string>& files,
                                     const sweep::Shard& shard) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (shard.contains(i)) out.push_back(files[i]);
  }
  return out;
}

namespace {

/// One input file while its runs are made: imported by the first of them, dropped after the last.
struct FileSlot {
  std::once_flag loaded;
  std::unique_ptr<Scenario> scenario;  ///< null when refused
  std::string refusal;
  int warnings = 0;
  std::size_t remaining = 0;  ///< runs not finished yet (guarded by the progress mutex)
};

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

void load_slot(FileSlot& slot, const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<std::string> warnings;
  auto scenario = load_commonroad(file, "", &warnings);
  slot.warnings = static_cast<int>(warnings.size());
  if (!scenario) {
    slot.refusal = one_line(scenario.error().message);
    return;
  }
  if (Status st = apply_overrides(scenario->params, overrides); !st) {
    slot.refusal = one_line(file + ": " + st.error().message);
    return;
  }
  scenario->name = fs::path(file).stem().string();
  slot.scenario = std::make_unique<Scenario>(std::move(scenario).value());
}

BenchmarkRow run_row(const RunOutcome& o, const Scenario& scenario) {
  const RunMetrics& m = o.metrics;
  BenchmarkRow row;
  row.evidence = solved_evidence(m, scenario.goal);
  row.solved = solved(row.evidence);
  row.feasibility = m.solution.feasibility;
  row.collision_events = m.safety.collision_events;
  row.at_fault_collisions = m.safety.at_fault_collisions;
  row.rear_contacts = static_cast<int>(
      std::count_if(m.safety.collisions.begin(), m.safety.collisions.end(),
                    [](const CollisionEvent& c) { return c.contact == ContactClass::kRear; }));
  row.ttc_min_s = m.safety.ttc_min;
  row.ok_cycles = m.status_ok;
  row.cycles = m.steps;
  for (const auto& [reason, cycles] : m.reason_cycles) {
    if (reason != to_string(PlanReason::kNone) && cycles > 0) row.non_ok_reasons[reason] = cycles;
  }
  row.plan_median_ms = m.timing.plan_median;
  row.plan_p99_ms = m.timing.plan_p99;
  row.wall_s = o.wall_s;
  return row;
}

/// Runs one guide on an imported file and writes its folder with solution.xml; the status
/// is that of the first file that could not be written.
BenchmarkRow run_guide(const Scenario& scenario, Guide guide, const fs::path& runs_dir,
                       Status& written) {
  SimulationResult records;
  const RunOutcome o = run_one({&scenario, guide, SamplingMode::kAdaptive}, runs_dir, &records);
  written = o.written;
  if (written && !runs_dir.empty()) {
    const std::string name(to_string(guide));
    written = write_solution(runs_dir / scenario.name / guide_folder(name, "adaptive"), scenario,
                             static_cast<std::size_t>(o.metrics.solution.steps));
  }
  BenchmarkRow row = run_row(o, scenario);
  auto bad = stress::find_non_finite(records);
  if (!bad) bad = stress::find_non_finite(metrics_to_json(o.metrics));
  row.non_finite = bad.value_or("");
  return row;
}

}  // namespace

namespace {

/// The state of one run_benchmark while its workers take the (file, guide) items.
class Runner {
 public:
  explicit Runner(const BenchmarkSpec& spec)
      : spec_(spec),
        nv_(spec.guides.size()),
        slots_(spec.files.size()),
        rows_(spec.files.size() * nv_),
        written_(rows_.size()),
        started_(rows_.size(), 0),
        runs_dir_(spec.out.empty() ? fs::path() : spec.out / "runs"),
        start_(std::chrono::steady_clock::now()) {
    for (FileSlot& s : slots_) s.remaining = nv_;
    progress_.files_total = spec.files.size();
    progress_.runs_total = rows_.size();
  }

  std::size_t items() const { return rows_.size(); }

  void run_item(std::size_t i) {
    if (interrupted()) return;  // after SIGINT / SIGTERM: start no further run
    started_[i] = 1;
    FileSlot& slot = slots_[i / nv_];
    const std::string& file = spec_.files[i / nv_];
    const Guide guide = spec_.guides[i % nv_];
    std::call_once(slot.loaded, [&] { load_slot(slot, file, spec_.overrides); });
    BenchmarkRow& row = rows_[i];
    if (slot.scenario) row = run_guide(*slot.scenario, guide, runs_dir_, written_[i]);
    row.file = file;
    row.guide = std::string(to_string(guide));
    row.refusal = slot.refusal;
    row.import_warnings = slot.warnings;
    report(i, slot);
  }

  BenchmarkResult result() && {
    BenchmarkResult r;
    r.interrupted = std::find(started_.begin(), started_.end(), 0) != started_.end();
    const auto failed =
        std::find_if(written_.begin(), written_.end(), [](const Status& st) { return !st; });
    if (failed != written_.end()) r.written = *failed;
    for (const Guide v : spec_.guides) r.record.guides.emplace_back(to_string(v));
    r.record.overrides = spec_.overrides;
    r.record.files_total = spec_.files.size();
    r.record.rows = std::move(rows_);
    return r;
  }

 private:
  /// After item i: the progress, with the file's rows when it was the file's last run.
  void report(std::size_t i, FileSlot& slot) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++progress_.runs_done;
    progress_.file_rows = nullptr;
    std::vector<BenchmarkRow> file_rows;
    if (--slot.remaining == 0) {
      slot.scenario.reset();
      ++progress_.files_done;
      progress_.refused += slot.refusal.empty() ? 0 : 1;
      const auto first = rows_.begin() + static_cast<std::ptrdiff_t>(i / nv_ * nv_);
      file_rows.assign(first, first + static_cast<std::ptrdiff_t>(nv_));
      progress_.file_rows = &file_rows;
    }
    progress_.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (spec_.progress) spec_.progress(progress_);
  }

  const BenchmarkSpec& spec_;
  const std::size_t nv_;
  std::vector<FileSlot> slots_;
  std::vector<BenchmarkRow> rows_;
  std::vector<Status> written_;
  std::vector<char> started_;  // not bool: each worker writes its own element
  const fs::path runs_dir_;
  const std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;  // guards progress_ and FileSlot::remaining
  BenchmarkProgress progress_;
};

}  // namespace

BenchmarkResult run_benchmark(const BenchmarkSpec& spec) {
  Runner runner(spec);
  // Items are (file, guide) in file order, so a file's runs are taken together and at most
  // about `jobs` files are held in memory at once.
  parallel_for(runner.items(), spec.jobs, [&](std::size_t i) { runner.run_item(i); });
  return std::move(runner).result();
}

}  // namespace apfplan::benchmark
