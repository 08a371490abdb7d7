// occ_kinematics: speed-ratio table of a plate profile.
//
//   in:  --profile SPEC (kinematics syntax), --step-mm, robot geometry (config/robot.yaml)
//   out: stdout: CSV s_front_mm,s_rear_mm,pitch_rad,q_centre,q_motor from s_front = 0
//        until the rear wheel has passed the last corner feature (--csv), or a summary
//   exit 1 (reason on stderr) if the profile cannot be crossed forward; 2 on bad flags
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/robot_config.h"
#include "common/share.h"
#include "kinematics/configuration.h"

namespace {

void PrintCsv(const occ::kin::ConfigurationTable& table) {
  std::printf("s_front_mm,s_rear_mm,pitch_rad,q_centre,q_motor\n");
  for (const auto& c : table.rows()) {
    std::printf("%.4f,%.4f,%.6f,%.6f,%.6f\n", c.s_front_m * 1e3, c.s_rear_m * 1e3, c.pitch_rad,
                c.q_centre, c.q_motor);
  }
}

void PrintSummary(const occ::kin::OffsetPath& path, const occ::kin::ConfigurationTable& table) {
  const auto &first = table.rows().front(), &last = table.rows().back();
  double q_min = 1e300, q_max = -1e300;
  for (const auto& c : table.rows()) {
    q_min = std::fmin(q_min, c.q_motor);
    q_max = std::fmax(q_max, c.q_motor);
  }
  std::printf("profile %s: %zu rows at %.3f mm, last corner feature ends at s = %.3f mm\n",
              path.name().c_str(), table.rows().size(), table.step_m() * 1e3,
              path.s_last_feature_m() * 1e3);
  std::printf("q_motor in [%.6f, %.6f]; pitch change %.6f rad\n", q_min, q_max,
              last.pitch_rad - first.pitch_rad);
  std::printf("motor rotation over the table: front %.6f rad, rear %.6f rad\n",
              last.motor_front_rad - first.motor_front_rad,
              last.motor_rear_rad - first.motor_rear_rad);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC kinematics: speed ratios of a rigid two-axle robot over a plate profile"};
  std::string spec, robot_file = occ::ResolveShared("config/robot.yaml");
  double step_mm = 0.1;
  bool csv = false;
  app.add_option("--profile", spec,
                 "flat, concave:DEG, convex:DEG, iprofile:THICKNESS_MM, step:HEIGHT_MM, "
                 "lprofile[:OVERHANG_MM], tprofile[:OVERHANG_MM], bulb, triangle, "
                 "poly:x0,y0;x1,y1;... (mm, first segment along +x)")
      ->required();
  app.add_option("--step-mm", step_mm, "table step of the front wheel centre [mm]")
      ->check(CLI::Range(1e-4, 100.0));
  app.add_option("--robot", robot_file, "robot config (wheel radius and distance)");
  app.add_flag("--csv", csv, "print the table as CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    const occ::RobotConfig robot = occ::LoadRobotConfig(robot_file);
    const occ::kin::OffsetPath path(occ::kin::ProfileFromSpec(spec), robot.geometry.wheel_radius_m);
    const auto table =
        occ::kin::ConfigurationTable::Build(path, robot.geometry.wheel_distance_m, step_mm * 1e-3);
    if (csv) {
      PrintCsv(table);
    } else {
      PrintSummary(path, table);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "occ_kinematics: %s\n", e.what());
    return 1;
  }
  return 0;
}
