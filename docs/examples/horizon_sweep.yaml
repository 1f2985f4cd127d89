# The planning horizon against the action precision, with stochastic action selection:
#   ecaif bench --backend symbolic --agent ecaif --seeds 100 \
#       --set agent.selection=stochastic --sweep docs/examples/horizon_sweep.yaml
# (docs/results.md, "Beyond the paper").
format: ecaif-sweep/1
parameters:
  agent.policy_len: [2, 3, 4, 5]
  agent.alpha: [1, 4, 16]
