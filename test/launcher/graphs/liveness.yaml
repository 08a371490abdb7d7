name: liveness
record: false
nodes:
  - name: hanger
    command: occ_test_node --name hanger --hang-after-s 0.3 --hang-once-file ${RUN_DIR}/hung
    restart: always
  - {name: finisher, command: occ_test_node --name finisher --exit-after-s 2.5, ends_graph: true}
