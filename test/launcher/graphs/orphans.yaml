name: orphans
record: true
nodes:
  - {name: orphan_a, command: occ_test_node --name orphan_a}
  - {name: orphan_b, command: occ_test_node --name orphan_b}
