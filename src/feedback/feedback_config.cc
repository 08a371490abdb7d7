#include "feedback/feedback_config.h"

#include "common/config.h"

namespace occ::feedback {
namespace {

Config Read(const ConfigReader& c, const RobotConfig& robot) {
  Config cfg;
  cfg.mode = c.GetEnum("mode", {"default", "thesis"}, "default") == "thesis" ? Mode::kThesis
                                                                             : Mode::kDefault;
  if (c.Has("thesis")) {
    const ConfigReader t = c.Child("thesis");
    cfg.thesis_margin_nm = t.GetDouble("margin_nm", cfg.thesis_margin_nm, Range::NonNegative());
    cfg.thesis_delta_vel_m_s_per_nm = t.GetDouble(
        "delta_vel_m_s_per_nm", cfg.thesis_delta_vel_m_s_per_nm, Range::Closed(0.0, 1.0));
    t.Finish();
  }
  if (c.Has("default")) {
    const ConfigReader d = c.Child("default");
    cfg.kp_m_s_per_nm = d.GetDouble("kp_m_s_per_nm", cfg.kp_m_s_per_nm, Range::Closed(0.0, 10.0));
    cfg.ki_m_s_per_nm_s =
        d.GetDouble("ki_m_s_per_nm_s", cfg.ki_m_s_per_nm_s, Range::Closed(0.0, 100.0));
    cfg.margin_nm = d.GetDouble("margin_nm", cfg.margin_nm, Range::Closed(0.0, 10.0));
    cfg.max_slowdown = d.GetDouble("max_slowdown", cfg.max_slowdown, Range::Closed(0.0, 2.0));
    cfg.max_rate_m_s2 = d.GetDouble("max_rate_m_s2", cfg.max_rate_m_s2, Range::Positive());
    cfg.filter_hz = d.GetDouble("filter_hz", cfg.filter_hz, Range::Closed(0.1, 1000.0));
    d.Finish();
  }
  cfg.stale_timeout_s =
      c.GetDouble("stale_timeout_ms", cfg.stale_timeout_s * 1e3, Range::Positive()) * 1e-3;
  c.Finish();
  cfg.wheel_radius_m = robot.geometry.wheel_radius_m;
  cfg.rotor_inertia_wheel_kg_m2 =
      robot.motor.rotor_inertia_kg_m2 * robot.gear_ratio * robot.gear_ratio;
  return cfg;
}

}  // namespace

Config LoadConfig(const std::string& path, const RobotConfig& robot) {
  return Read(ConfigReader::FromFile(path), robot);
}

Config ParseConfig(const std::string& yaml, const std::string& origin, const RobotConfig& robot) {
  return Read(ConfigReader::FromString(yaml, origin), robot);
}

void ApplyCalibration(const std::string& path, Config* config) {
  const ConfigReader c = ConfigReader::FromFile(path);
  const ConfigReader f = c.Child("feedback");
  config->kp_m_s_per_nm = f.GetDouble("kp_m_s_per_nm", Range::Closed(0.0, 10.0));
  config->ki_m_s_per_nm_s = f.GetDouble("ki_m_s_per_nm_s", Range::Closed(0.0, 100.0));
  config->margin_nm = f.GetDouble("margin_nm", Range::Closed(0.0, 10.0));
  // The rest of the calibration file (motor constants, fit statistics) is the
  // drivetrain's and the report's; only the feedback section is checked here.
  f.Ignore("model");
  f.Ignore("fit");
  f.Finish();
}

}  // namespace occ::feedback
