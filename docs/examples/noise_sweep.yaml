# EC-AIF and the baseline under rising observation noise (each observed hand or object value
# reports a uniformly drawn other grid point with this probability; docs/scenarios.md, Faults):
#   ecaif bench --seeds 100 --sweep docs/examples/noise_sweep.yaml
# (docs/results.md, "Beyond the paper").
format: ecaif-sweep/1
parameters:
  faults.observation_noise: [0, 0.05, 0.1, 0.2]
