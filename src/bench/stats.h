// Order statistics of timing samples, and the /proc figures of a process.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace occ::bench {

struct Summary {
  int64_t count = 0;
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;  // in the samples' unit
};

// Nearest-rank percentiles (p in [0, 1]) of `samples`; all zero when empty.
Summary Summarize(std::vector<double> samples);
double Median(std::vector<double> samples);

// CPU time (user + system, clock ticks) and memory of a live process, from
// /proc/PID/stat and /proc/PID/status; empty if the process is gone.
struct ProcSample {
  int64_t cpu_ticks = 0;
  int64_t rss_kb = 0;  // VmRSS
  int64_t hwm_kb = 0;  // VmHWM: peak resident set
};
std::optional<ProcSample> SampleProc(pid_t pid);
double ClockTicksPerSecond();

}  // namespace occ::bench
