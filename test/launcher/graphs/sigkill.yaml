name: sigkill
record: false
nodes:
  - {name: stubborn, command: occ_test_node --name stubborn --ignore-term, wait_ready: false,
     stop_timeout_s: 0.5}
  - {name: finisher, command: occ_test_node --name finisher --exit-after-s 0.3, ends_graph: true}
