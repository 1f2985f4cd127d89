# Grasp slips of every probability in {0, 0.05, 0.1, 0.2} (faults.grasp_slip.probability: each
# carry loses its grip force for 0.3 s from a seeded moment), for EC-AIF and the baseline:
#   ecaif run scenarios/data/paper.yaml --backend mujoco --seeds 100 --sweep docs/examples/slip_sweep.yaml
# (the slips turn on the models' displaced-object values: agent.displaced_objects is auto)
# (docs/reliability.md, "Measured: recovery from faults"; figures/outcomes.png shows the
# causes of failure per case and condition).
format: ecaif-sweep/1
parameters:
  faults.grasp_slip.probability: [0, 0.05, 0.1, 0.2]
