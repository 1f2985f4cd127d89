format: ecaif-sweep/1
parameters:
  faults.observation_noise: [0, 0.05]
  agent.alpha: [1, 16]
