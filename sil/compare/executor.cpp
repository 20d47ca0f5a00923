#include "sil/compare/executor.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

namespace windhover::sil {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kAutoDelay_s = 2.0;
constexpr auto kRedraw = std::chrono::milliseconds(200);
constexpr int kBarWidth = 30;

void draw_bar(std::size_t done, std::size_t total, double elapsed_s) {
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * kBarWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBarWidth - filled), '.');
  const double eta_s = done == 0 ? 0.0 : elapsed_s * (1.0 - fraction) / fraction;
  std::fprintf(stderr, "\r[%s] %zu/%zu flights, %.0f s, about %.0f s left   ", bar.c_str(), done, total, elapsed_s,
               eta_s);
  std::fflush(stderr);
}

}  // namespace

unsigned default_thread_count() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1U : n;
}

std::vector<RunResult> run_jobs(const std::vector<Job>& jobs, const std::function<RunResult(const Job&)>& run,
                                unsigned threads, ProgressMode progress) {
  std::vector<RunResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;  // guards error and `finished`, with `wake`
  std::condition_variable wake;
  unsigned finished = 0;  // workers that have returned

  const auto work = [&] {
    while (!failed.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) {
        return;
      }
      try {
        results[i] = run(jobs[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) {
          error = std::current_exception();
        }
        failed.store(true);
        return;
      }
      done.fetch_add(1);
    }
  };
  const auto worker = [&] {
    work();
    const std::lock_guard<std::mutex> lock(mutex);
    ++finished;
    wake.notify_all();
  };

  const unsigned count = std::max(1U, std::min<unsigned>(threads, static_cast<unsigned>(jobs.size())));
  std::vector<std::thread> pool;
  pool.reserve(count);
  for (unsigned t = 0; t < count; ++t) {
    pool.emplace_back(worker);
  }

  const auto start = Clock::now();
  bool drawn = false;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!wake.wait_for(lock, kRedraw, [&] { return finished == count; })) {
      const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
      if (progress == ProgressMode::kForced || (progress == ProgressMode::kAuto && elapsed_s >= kAutoDelay_s)) {
        draw_bar(done.load(), jobs.size(), elapsed_s);
        drawn = true;
      }
    }
  }
  for (std::thread& t : pool) {
    t.join();
  }
  if (drawn) {
    draw_bar(done.load(), jobs.size(), std::chrono::duration<double>(Clock::now() - start).count());
    std::fputc('\n', stderr);
  }
  if (error) {
    std::rethrow_exception(error);
  }
  return results;
}

}  // namespace windhover::sil
