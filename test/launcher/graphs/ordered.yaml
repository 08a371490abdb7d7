name: ordered
record: true
nodes:
  - {name: first, command: occ_test_node --name first --ready-after-s 0.4}
  - {name: second, command: occ_test_node --name second}
  - {name: finisher, command: occ_test_node --name finisher --exit-after-s 0.5, ends_graph: true}
