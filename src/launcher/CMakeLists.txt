occ_library(occ_launcher SOURCES graph.cc check.cc exec.cc supervisor.cc isolation.cc systemd.cc
            DEPS occ_common nlohmann_json::nlohmann_json)
occ_executable(occ_launch SOURCES main.cc DEPS occ_launcher CLI11::CLI11)
# The real lcm-logger binary (not the venv's Python wrapper, docs/DESIGN.md §4).
target_compile_definitions(occ_launch PRIVATE OCC_LCM_BIN_DIR="${OCC_LCM_PREFIX}/bin")
