"""Times ecaif.Agent on bench/perf's failed-move probe (BM_FailedMove): the paper's EC-AIF model
of S1b given as pymdp takes it (dense numpy object arrays, one joint factor, no layout stated),
at rest, given its first observation five times from a fresh start while it chooses a move each
time. Prints the median CPU and wall time per decision over 30 such runs (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/failed_move_timing.py [policy_len...]
"""

import sys
import time

import numpy as np

import ecaif
# the model as pymdp takes it, read as the S1b example reads it (this script runs from its own
# folder, examples/python/, so the example imports as a module; its main() does not run)
from s1b_agent import load_model


def main():
    horizons = [int(a) for a in sys.argv[1:]] or [4, 8]
    fixture, A, B, C, D = load_model()
    obs = fixture["steps"][0]["obs"]
    for policy_len in horizons:
        start = time.perf_counter()
        agent = ecaif.Agent(A=A, B=B, C=C, D=D, policy_len=policy_len)
        built = time.perf_counter() - start
        cpu, wall = [], []
        for _ in range(30):
            agent.action = None  # a fresh start: the next prior is D
            agent.reset()
            c, w = time.process_time(), time.perf_counter()
            for _ in range(5):
                agent.infer_states(obs)
                agent.infer_policies()
                agent.sample_action()
            cpu.append((time.process_time() - c) / 5)
            wall.append((time.perf_counter() - w) / 5)
        print(f"policy_len {policy_len}: built in {built:.2f} s (layout {agent.components}); "
              f"per decision CPU {np.median(cpu) * 1e3:.2f} ms, "
              f"wall {np.median(wall) * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
