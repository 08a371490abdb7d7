name: simulated
record: false
nodes:
  - {name: sim, command: occ_test_node --name sim --exit-after-s 0.3, simulator: true,
     ends_graph: true}
