format: ecaif-sweep/1
parameters:
  agent.gamma: [4, 16]
  robots.UR5e.home: [P1]
