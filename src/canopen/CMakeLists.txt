# CANopen subset for CiA 402 drives: codec, SDO, PDO, heartbeat, 402 state machine,
# frame transports (in-memory and SocketCAN). See README.md.
find_library(OCC_SOCKETCAN_LIB socketcan REQUIRED)
occ_library(occ_canopen
  SOURCES codec.cc object_dictionary.cc pdo.cc sdo_client.cc heartbeat.cc cia402.cc
          memory_bus.cc can_socket.cc local_bus.cc bus_load.cc
  DEPS ${OCC_SOCKETCAN_LIB})
