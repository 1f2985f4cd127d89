# Expected success-rate bands of the default benchmark (`ecaif bench`: every case of
# scenarios/data/paper.yaml x both agents on MuJoCo). `ecaif check DIR --expect
# bench/expected.yaml` fails when a rate's whole 95% Wilson interval leaves its band.
# EC-AIF: the paper's table, >= 95% in every case. The agent-centric baseline: it solves S1a
# and S2a (the target is in UR5e's reach) and fails the rest (docs/method.md explains why).
format: ecaif-expect/1
cases:
  S1a: {ecaif: [0.95, 1.0], aif: [0.95, 1.0]}
  S1b: {ecaif: [0.95, 1.0], aif: [0.0, 0.05]}
  S1c: {ecaif: [0.95, 1.0], aif: [0.0, 0.05]}
  S2a: {ecaif: [0.95, 1.0], aif: [0.95, 1.0]}
  S2b: {ecaif: [0.95, 1.0], aif: [0.0, 0.05]}
  S2c: {ecaif: [0.95, 1.0], aif: [0.0, 0.05]}
