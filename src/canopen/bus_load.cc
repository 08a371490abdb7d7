#include "canopen/bus_load.h"

#include <cstdio>

#include "canopen/frame.h"

namespace occ::canopen {

BusLoad ComputeBusLoad(const std::vector<CyclicFrame>& frames, double bitrate_bit_s) {
  BusLoad load;
  for (const CyclicFrame& f : frames) {
    load.nominal_percent += 100.0 * FrameBitsNominal(f.data_bytes) * f.frames_per_s / bitrate_bit_s;
    load.worst_percent += 100.0 * FrameBitsWorstCase(f.data_bytes) * f.frames_per_s / bitrate_bit_s;
  }
  return load;
}

std::string DescribeBusLoad(const std::vector<CyclicFrame>& frames, double bitrate_bit_s) {
  std::string out;
  char line[160];
  for (const CyclicFrame& f : frames) {
    const BusLoad l = ComputeBusLoad({f}, bitrate_bit_s);
    std::snprintf(line, sizeof line,
                  "  %-24s %d B  %7.1f /s  %3d/%3d bit  %5.2f %% (%5.2f %% worst)\n",
                  f.what.c_str(), f.data_bytes, f.frames_per_s, FrameBitsNominal(f.data_bytes),
                  FrameBitsWorstCase(f.data_bytes), l.nominal_percent, l.worst_percent);
    out += line;
  }
  const BusLoad t = ComputeBusLoad(frames, bitrate_bit_s);
  std::snprintf(line, sizeof line, "  total at %.0f bit/s: %.1f %% nominal, %.1f %% worst case",
                bitrate_bit_s, t.nominal_percent, t.worst_percent);
  out += line;
  return out;
}

}  // namespace occ::canopen
