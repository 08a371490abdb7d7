name: never
record: false
nodes:
  - {name: steady, command: occ_test_node --name steady}
  - {name: crasher, command: occ_test_node --name crasher --crash-after-s 0.3, restart: never}
