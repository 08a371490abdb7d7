name: respawn
record: false
nodes:
  - name: crasher
    command: occ_test_node --name crasher --crash-after-s 0.3 --crash-once-file ${RUN_DIR}/crashed
    restart: always
  - {name: finisher, command: occ_test_node --name finisher --exit-after-s 1.0, ends_graph: true}
