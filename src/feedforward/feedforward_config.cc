#include "feedforward/feedforward_config.h"

#include "common/config.h"

namespace occ::ff {
namespace {

FeedforwardConfig Read(const ConfigReader& c, const RobotConfig& robot) {
  FeedforwardConfig cfg;
  cfg.mode = *ParseMode(c.GetEnum("mode", {"exact", "thesis-time", "thesis-travel"}, "exact"));
  cfg.table_step_m =
      c.GetDouble("table_step_mm", cfg.table_step_m * 1e3, Range::Closed(0.001, 1.0)) * 1e-3;
  cfg.stale_timeout_s =
      c.GetDouble("stale_timeout_ms", cfg.stale_timeout_s * 1e3, Range::Positive()) * 1e-3;
  cfg.max_step_s =
      c.GetDouble("max_step_ms", cfg.max_step_s * 1e3, Range::Closed(0.1, 1000.0)) * 1e-3;
  if (c.HasChild("cam")) {
    const ConfigReader k = c.Child("cam");
    cfg.cam_gain_per_s = k.GetDouble("gain_per_s", cfg.cam_gain_per_s, Range::Closed(0.0, 200.0));
    cfg.cam_max_fraction =
        k.GetDouble("max_fraction", cfg.cam_max_fraction, Range::Closed(0.0, 1.0));
    k.Finish();
  }
  if (c.HasChild("smoothing")) {
    const ConfigReader s = c.Child("smoothing");
    cfg.smoothing_s =
        s.GetDouble("duration_ms", cfg.smoothing_s * 1e3, Range::Closed(0.0, 200.0)) * 1e-3;
    cfg.step_threshold = s.GetDouble("step_threshold", cfg.step_threshold, {0.0, 1.0, true, false});
    s.Finish();
  }
  if (c.HasChild("limits")) {
    const ConfigReader l = c.Child("limits");
    cfg.max_plan_speed_m_s =
        l.GetDouble("max_plan_speed_m_s", cfg.max_plan_speed_m_s, Range::Positive());
    cfg.max_distance_m = l.GetDouble("max_distance_m", cfg.max_distance_m, Range::Positive());
    cfg.abort_backoff_m = l.GetDouble("abort_backoff_m", cfg.abort_backoff_m, Range::Positive());
    cfg.max_table_rows = l.GetInt("max_table_rows", cfg.max_table_rows, 1000, 20000000);
    cfg.thesis_max_ratio =
        l.GetDouble("thesis_max_ratio", cfg.thesis_max_ratio, Range::Closed(1.0, 100.0));
    l.Finish();
  }
  c.Finish();
  cfg.wheel_radius_m = robot.geometry.wheel_radius_m;
  cfg.wheel_distance_m = robot.geometry.wheel_distance_m;
  return cfg;
}

}  // namespace

std::optional<Mode> ParseMode(const std::string& name) {
  if (name == "exact") return Mode::kExact;
  if (name == "thesis-time") return Mode::kThesisTime;
  if (name == "thesis-travel") return Mode::kThesisTravel;
  return std::nullopt;
}

FeedforwardConfig LoadConfig(const std::string& path, const RobotConfig& robot) {
  return Read(ConfigReader::FromFile(path), robot);
}

FeedforwardConfig ParseConfig(const std::string& yaml, const std::string& origin,
                              const RobotConfig& robot) {
  return Read(ConfigReader::FromString(yaml, origin), robot);
}

}  // namespace occ::ff
