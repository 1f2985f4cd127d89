# EC-AIF with a noisy observation model at the noise levels where the approximate planner's
# cut would leave the belief dense (so every decision is exact): a_noise 0.1 and 0.2, with 5 %
# injected observation noise. Without injected noise the symbolic world is seed-independent,
# so those rows need no 100 seeds (docs/examples/a_noise_sweep.yaml has them at 10).
#   ecaif bench scenarios/data/paper.yaml --backend symbolic --agent ecaif --seeds 100 \
#       --sweep docs/examples/a_noise_high_sweep.yaml
# (docs/results.md, "100 seeds per case at a_noise 0.1 and 0.2").
format: ecaif-sweep/1
parameters:
  agent.a_noise: [0.1, 0.2]
  faults.observation_noise: [0.05]
