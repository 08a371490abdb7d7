occ_test(canopen_test
  SOURCES codec_test.cc sdo_pdo_test.cc cia402_heartbeat_test.cc can_socket_test.cc
          local_bus_test.cc
  DEPS occ_canopen)
