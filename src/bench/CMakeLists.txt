# Benchmarks of docs/DESIGN.md 7 (README.md): ./occ bench.
occ_library(occ_bench_lib SOURCES stats.cc children.cc pipeline.cc in_process.cc report.cc
            DEPS occ_compose occ_launcher occ_kinematics occ_sim_physics occ_common
                 nlohmann_json::nlohmann_json)
occ_executable(occ_bench NO_INSTALL SOURCES main.cc DEPS occ_bench_lib CLI11::CLI11)
# The bare hop the pipeline is compared with.
occ_executable(occ_bench_relay NO_INSTALL SOURCES relay_main.cc DEPS occ_common CLI11::CLI11)
