#include "core/sweep/sweep_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "core/common/interrupt.h"

namespace apfplan::sweep {
namespace {

// The indices whose runs the database does not hold yet; the others count as skipped.
std::vector<std::size_t> runs_to_do(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                                    const std::set<std::string>& done_ids,
                                    SweepProgress& progress) {
  std::vector<std::size_t> todo;
  for (const std::size_t i : indices) {
    if (done_ids.count(plan.runs.at(i).id) > 0) {
      ++progress.skipped;
    } else {
      todo.push_back(i);
    }
  }
  progress.done = progress.skipped;
  return todo;
}

// A committed run in the progress counts.
void count_commit(RunStatus status, SweepProgress& progress) {
  ++progress.done;
  switch (status) {
    case RunStatus::kOk:
      ++progress.ok;
      break;
    case RunStatus::kCollision:
      ++progress.collisions;
      break;
    case RunStatus::kError:
      ++progress.errors;
      break;
  }
}

}  // namespace

RunnerResult run_sweep_plan(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                            SweepDb& db, const RunnerOptions& options) {
  RunnerResult result;
  SweepProgress& progress = result.progress;
  progress.total = indices.size();
  auto done_ids = db.run_ids();
  if (!done_ids) {
    result.written = done_ids.error();
    return result;
  }
  const std::vector<std::size_t> todo = runs_to_do(plan, indices, *done_ids, progress);
  if (todo.empty()) return result;

  std::mutex mutex;
  std::condition_variable ready;
  std::deque<RunRecord> queue;
  std::size_t producers_left = 0;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();

  auto worker = [&] {
    for (std::size_t k = next++; k < todo.size() && !stop && !interrupted(); k = next++) {
      RunRecord record = execute_run(plan, plan.runs[todo[k]]);
      {
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(std::move(record));
      }
      ready.notify_one();
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      --producers_left;
    }
    ready.notify_one();
  };

  auto writer = [&] {
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait(lock, [&] { return !queue.empty() || producers_left == 0; });
      if (queue.empty()) return;
      RunRecord record = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      if (!result.written) continue;  // drain after an error, committing nothing more
      if (Status st = db.insert(record); !st) {
        result.written = st;
        stop = true;
        continue;
      }
      count_commit(record.status, progress);
      progress.elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (options.on_commit) options.on_commit(record, progress);
    }
  };

  const int threads =
      std::clamp(options.jobs, 1, static_cast<int>(std::min<std::size_t>(todo.size(), 4096)));
  producers_left = static_cast<std::size_t>(threads);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  std::thread writer_thread(writer);
  for (auto& th : pool) th.join();
  writer_thread.join();
  progress.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace apfplan::sweep
