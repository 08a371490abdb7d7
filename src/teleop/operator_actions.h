// An operator's actions besides driving: announce an edge by eye (as on the thesis'
// robot), cancel the last announcement, engage or release the e-stop. Gamepad buttons and
// keyboard keys map to them (config/teleop.yaml, keyboard_mapper.h); OperatorActions turns
// them into the messages. Pure: no clock, no LCM.
//
//   concave_90, concave_135, convex_270, iprofile -> obstacle_t, source "operator",
//       distance = announce.distance_m (the leading wheel's distance to the edge the operator
//       sees), direction = the sign of the commanded speed, seq = the action's wall-clock
//       time in us (distinct from ./occ announce's and from other teleops')
//   cancel          -> obstacle_t kind "cancel", revises the last announcement
//   estop / estop_release -> estop_t, source "gamepad" / "keyboard": only this source's
//       release lifts its e-stop (a reconnect sends none; the bridge latches)
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "occ/estop_t.hpp"
#include "occ/obstacle_t.hpp"

namespace occ::teleop {

enum class Action { kConcave90, kConcave135, kConvex270, kIProfile, kCancel, kEstop, kRelease };

// Config names: concave_90, concave_135, convex_270, iprofile, cancel, estop, estop_release.
std::optional<Action> ActionFromName(const std::string& name);
const char* ActionName(Action a);
// The list of names, for error messages.
std::string ActionNames();

struct AnnounceConfig {
  double distance_m = 0.05;       // leading wheel to the edge when the operator announces it
  double iprofile_size_m = 0.01;  // plate thickness of an announced I-profile
};

struct ActionMessages {
  std::optional<occ::obstacle_t> obstacle;
  std::optional<occ::estop_t> estop;
  std::string text;  // what happened, for the operator's screen and the log
};

class OperatorActions {
 public:
  // `estop_source`: "gamepad" or "keyboard".
  OperatorActions(std::string estop_source, const AnnounceConfig& config)
      : estop_source_(std::move(estop_source)), config_(config) {}
  // `linear_speed_m_s`: the command being sent (its sign is the direction of travel).
  ActionMessages On(Action a, int64_t wall_us, double linear_speed_m_s);
  bool estop_sent() const { return estop_sent_; }

 private:
  std::string estop_source_;
  AnnounceConfig config_;
  int64_t last_seq_ = -1;  // of the last announcement, for a cancel
  int64_t seq_ = 0;        // last seq used (kept increasing within one wall-clock us)
  bool estop_sent_ = false;
};

}  // namespace occ::teleop
