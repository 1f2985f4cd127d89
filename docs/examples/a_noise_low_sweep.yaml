# EC-AIF with a noisy observation model at the noise levels where the approximate planner
# (agent.prune_mass 0.01) cuts the belief: a_noise 0, 0.01 and 0.05, each with and without 5 %
# injected observation noise:
#   ecaif bench scenarios/data/paper.yaml --backend symbolic --agent ecaif --seeds 100 \
#       --sweep docs/examples/a_noise_low_sweep.yaml --set agent.prune_mass=0.01
# (docs/results.md, "100 seeds per case with the approximate planner").
format: ecaif-sweep/1
parameters:
  agent.a_noise: [0, 0.01, 0.05]
  faults.observation_noise: [0, 0.05]
