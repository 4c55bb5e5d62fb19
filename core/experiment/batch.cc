#include "core/experiment/batch.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/run_files.h"
#include "core/sim/simulator.h"

namespace apfplan {

int default_jobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

RunOutcome run_one(const RunJob& job, const std::filesystem::path& out_dir,
                   SimulationResult* records) {
  RunOutcome out;
  out.job = job;
  const Scenario& scenario = *job.scenario;
  PlannerConfig config;
  config.guide = job.guide;
  config.sampling = job.sampling;
  const auto start = std::chrono::steady_clock::now();
  Simulator sim(scenario, scenario.params, config);
  SimulationResult result = sim.run(job.keep_inputs ? &out.inputs : nullptr);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string guide(to_string(job.guide)), sampling(to_string(job.sampling));
  out.metrics = compute_metrics(scenario, scenario.params, result, guide, sampling);
  if (!out_dir.empty()) {
    const auto dir = out_dir / scenario.name / guide_folder(guide, sampling);
    out.written = write_run_csv(dir, result);
    if (out.written) {
      out.written =
          write_file_atomic(dir / "summary.json", metrics_to_json(out.metrics).dump(2) + "\n");
    }
  }
  if (records) *records = std::move(result);
  out.completed = true;
  return out;
}

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) body(i);
  };
  const int n = std::clamp(threads, 1, std::max(1, static_cast<int>(count)));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

std::vector<RunOutcome> run_jobs(const std::vector<RunJob>& jobs, int threads,
                                 const std::filesystem::path& out_dir,
                                 const std::function<void(const RunOutcome&, int done)>& progress) {
  std::vector<RunOutcome> outcomes(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) outcomes[i].job = jobs[i];
  std::mutex progress_mutex;
  int done = 0;
  parallel_for(jobs.size(), threads, [&](std::size_t i) {
    if (interrupted()) return;  // after SIGINT / SIGTERM: start no further job
    outcomes[i] = run_one(jobs[i], out_dir);
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(outcomes[i], ++done);
    }
  });
  return outcomes;
}

}  // namespace apfplan
