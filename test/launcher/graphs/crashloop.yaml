name: crashloop
record: false
nodes:
  - {name: steady, command: occ_test_node --name steady}
  - name: looper
    command: occ_test_node --name looper --crash-after-s 0.05
    restart: always
    wait_ready: false
    required: ${REQUIRED}
  - {name: finisher, command: occ_test_node --name finisher --exit-after-s 5, ends_graph: true}
vars:
  REQUIRED: "true"
