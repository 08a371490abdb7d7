#include "bench/stats.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace occ::bench {

namespace {

double Rank(const std::vector<double>& sorted, double p) {
  const size_t n = sorted.size();
  const size_t k = static_cast<size_t>(std::ceil(p * static_cast<double>(n)));
  return sorted[std::min(n - 1, k == 0 ? 0 : k - 1)];
}

}  // namespace

Summary Summarize(std::vector<double> samples) {
  Summary s;
  s.count = static_cast<int64_t>(samples.size());
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.p50 = Rank(samples, 0.50);
  s.p90 = Rank(samples, 0.90);
  s.p99 = Rank(samples, 0.99);
  s.max = samples.back();
  return s;
}

double Median(std::vector<double> samples) { return Summarize(std::move(samples)).p50; }

double ClockTicksPerSecond() { return static_cast<double>(sysconf(_SC_CLK_TCK)); }

std::optional<ProcSample> SampleProc(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream stat(dir + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // Fields after the command name (which may hold spaces) start at field 3 (state);
  // utime and stime are fields 14 and 15 (proc(5)).
  const size_t close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 2));
  std::string f;
  ProcSample s;
  for (int field = 3; field <= 15 && fields >> f; ++field) {
    if (field == 14 || field == 15) s.cpu_ticks += std::stoll(f);
  }
  std::ifstream status(dir + "/status");
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) s.rss_kb = std::stoll(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) s.hwm_kb = std::stoll(line.substr(6));
  }
  return s;
}

}  // namespace occ::bench
