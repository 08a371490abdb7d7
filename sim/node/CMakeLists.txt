# occ_sim: the simulator behind the motor bridge's LCM interface (sim/README.md).
occ_library(occ_sim_node SOURCES sim_lcm.cc sim_node.cc announcer.cc DEPS occ_sim_physics occ_common)
occ_executable(occ_sim SOURCES main.cc DEPS occ_sim_node CLI11::CLI11)
