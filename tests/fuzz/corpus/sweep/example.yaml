# A parameter sweep for `ecaif bench --sweep docs/examples/sweep.yaml`: every combination of
# the values below (2 x 2 = 4) is one condition of the batch, named after its overrides
# ("agent.policy_len=3 agent.gamma=4"), in this order with the last key varying fastest.
# Keys are scenario override keys under agent. or faults. (docs/scenarios.md).
format: ecaif-sweep/1
parameters:
  agent.policy_len: [3, 4]
  agent.gamma: [4, 16]
