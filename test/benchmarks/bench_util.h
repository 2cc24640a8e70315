#pragma once
// Timing and memory helpers shared by the benchmark programs. Repeated measurements run through
// Google Benchmark (measure(): its timers, repetitions and run loop, with a reporter that keeps
// every run instead of printing Google Benchmark's own table), so each program still prints
// only its markdown table; the medians are taken here (the middle run of an odd count).
// Work that a program measures once (a whole parallel job, a whole experiment) uses the plain
// clock below.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mrg_bench {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <typename T>
T median(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? T() : v[v.size() / 2];
}

// Peak resident memory of this process so far, in MB.
inline double peakMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Per run of measure(): wall seconds, CPU seconds and the counters the body set.
struct Measured {
  std::vector<double> wall, cpu;
  std::map<std::string, std::vector<double>> counters;
  double medianWall() const { return median(wall); }
  double medianCpu() const { return median(cpu); }
  double medianCounter(const std::string& name) const {
    const auto it = counters.find(name);
    return it == counters.end() ? 0.0 : median(it->second);
  }
};

namespace detail {
// Keeps each repetition's times and counters; prints nothing.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CollectingReporter(Measured& out) : out_(out) {}
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred || run.iterations == 0) continue;
      const double iterations = static_cast<double>(run.iterations);
      out_.wall.push_back(run.real_accumulated_time / iterations);
      out_.cpu.push_back(run.cpu_accumulated_time / iterations);
      for (const auto& [name, counter] : run.counters) out_.counters[name].push_back(counter.value);
    }
  }

 private:
  Measured& out_;
};
}  // namespace detail

// Runs body `runs` times as one Google Benchmark: one iteration per repetition, the wall time
// and the CPU time of the calling thread (process_cpu: of the whole process, all threads). The
// body may set state.counters["name"] (one value per run). An exception thrown by the body is
// rethrown here after the benchmark stops.
inline Measured measure(const std::string& name, int runs, const std::function<void(benchmark::State&)>& body,
                        bool process_cpu = false) {
  std::exception_ptr error;
  benchmark::internal::Benchmark* b =
      benchmark::RegisterBenchmark(name.c_str(), [&body, &error](benchmark::State& state) {
        for (auto _ : state) {
          try {
            body(state);
          } catch (...) {
            error = std::current_exception();
            state.SkipWithError("exception");
            break;
          }
        }
      });
  b->Iterations(1)->Repetitions(runs)->Unit(benchmark::kSecond);
  if (process_cpu) b->MeasureProcessCPUTime();
  Measured out;
  detail::CollectingReporter reporter(out);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::ClearRegisteredBenchmarks();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace mrg_bench
