// Bus load of the cyclic traffic: each frame kind's bits on the wire (frame.h) times
// its rate, over the bitrate. Nominal uses 47 + 8n bits, worst case adds the maximum
// stuff bits (8-byte frame: 111 and 135 bits, docs/DESIGN.md §5).
#pragma once

#include <string>
#include <vector>

namespace occ::canopen {

struct CyclicFrame {
  std::string what;  // "SYNC", "RPDO1 x4", ...
  int data_bytes;
  double frames_per_s;
};

struct BusLoad {
  double nominal_percent = 0.0;
  double worst_percent = 0.0;
};

BusLoad ComputeBusLoad(const std::vector<CyclicFrame>& frames, double bitrate_bit_s);
// One line per frame kind and a total, for the start-up log.
std::string DescribeBusLoad(const std::vector<CyclicFrame>& frames, double bitrate_bit_s);

}  // namespace occ::canopen
