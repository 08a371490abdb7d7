#include "teleop/operator_actions.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

namespace occ::teleop {
namespace {

constexpr std::array<std::pair<Action, const char*>, 7> kNames{{
    {Action::kConcave90, "concave_90"},
    {Action::kConcave135, "concave_135"},
    {Action::kConvex270, "convex_270"},
    {Action::kIProfile, "iprofile"},
    {Action::kCancel, "cancel"},
    {Action::kEstop, "estop"},
    {Action::kRelease, "estop_release"},
}};

occ::obstacle_t Announcement(int64_t utime, int64_t seq, const std::string& kind, double gamma,
                             double size_m, double distance_m, double linear_speed_m_s) {
  occ::obstacle_t m{};
  m.utime = utime;
  m.seq = seq;
  m.tick_seq = -1;
  m.source = "operator";
  m.kind = kind;
  m.gamma_deg = gamma;
  m.size_m = size_m;
  m.distance_m = distance_m;
  m.direction = linear_speed_m_s < 0.0 ? -1 : 1;
  return m;
}

}  // namespace

std::optional<Action> ActionFromName(const std::string& name) {
  for (const auto& [a, n] : kNames) {
    if (name == n) return a;
  }
  return std::nullopt;
}

const char* ActionName(Action a) {
  for (const auto& [b, n] : kNames) {
    if (a == b) return n;
  }
  return "?";
}

std::string ActionNames() {
  std::string out;
  for (const auto& [a, n] : kNames) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

ActionMessages OperatorActions::On(Action a, int64_t wall_us, double linear_speed_m_s) {
  ActionMessages out;
  const int64_t seq = seq_ = std::max(wall_us, seq_ + 1);
  const double d = config_.distance_m;
  char text[160];
  switch (a) {
    case Action::kConcave90:
    case Action::kConcave135:
    case Action::kConvex270:
    case Action::kIProfile: {
      const bool iprofile = a == Action::kIProfile;
      const double gamma = a == Action::kConcave90    ? 90.0
                           : a == Action::kConcave135 ? 135.0
                                                      : 270.0;
      const std::string kind = iprofile ? "iprofile" : gamma > 180.0 ? "convex" : "concave";
      out.obstacle = Announcement(wall_us, seq, kind, iprofile ? 0.0 : gamma,
                                  iprofile ? config_.iprofile_size_m : 0.0, d, linear_speed_m_s);
      std::snprintf(text, sizeof text, "announced %s %s in %.3f m (seq %lld)", kind.c_str(),
                    iprofile ? "" : (std::to_string(static_cast<int>(gamma)) + " deg").c_str(), d,
                    static_cast<long long>(seq));
      last_seq_ = seq;
      break;
    }
    case Action::kCancel:
      if (last_seq_ < 0) {
        out.text = "nothing announced to cancel";
        return out;
      }
      out.obstacle = Announcement(wall_us, seq, "cancel", 0.0, 0.0, 0.0, linear_speed_m_s);
      out.obstacle->revises = true;
      out.obstacle->revises_seq = last_seq_;
      std::snprintf(text, sizeof text, "cancelled announcement seq %lld",
                    static_cast<long long>(last_seq_));
      last_seq_ = -1;
      break;
    case Action::kEstop:
    case Action::kRelease: {
      occ::estop_t e{};
      e.utime = wall_us;
      e.seq = seq;
      e.source = estop_source_;
      e.engaged = a == Action::kEstop;
      e.reason = "operator";
      out.estop = e;
      estop_sent_ = e.engaged;
      std::snprintf(text, sizeof text, "%s", e.engaged ? "E-STOP sent" : "e-stop release sent");
      break;
    }
  }
  out.text = text;
  return out;
}

}  // namespace occ::teleop
