"""Times ecaif.Agent on bench/perf's failed-move probe (BM_FailedMove): the paper's EC-AIF model
of S1b given as pymdp takes it (dense numpy object arrays, one joint factor, no layout stated),
at rest, given its first observation five times from a fresh start while it chooses a move each
time. Prints the median CPU and wall time per decision over 30 such runs (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/failed_move_timing.py [policy_len...]
"""

import json
import pathlib
import sys
import time

import numpy as np

import ecaif

FIXTURE = (pathlib.Path(__file__).resolve().parents[2] / "tests" / "testdata" / "pymdp" /
           "world_ecaif_P5_L1.json")


def obj_array(arrays):
    """A numpy object array of `arrays`, as pymdp's utils.obj_array makes them."""
    out = np.empty(len(arrays), dtype=object)
    for i, a in enumerate(arrays):
        out[i] = a
    return out


def dense(spec):
    """The ndarray of a model-file array (docs/model-files.md)."""
    if "data" in spec:
        return np.asarray(spec["data"], dtype=np.float64).reshape(spec["shape"])
    out = np.zeros(spec["shape"])
    entries = np.asarray(spec["nonzeros"], dtype=np.float64)
    out[tuple(entries[:, :-1].astype(np.int64).T)] = entries[:, -1]
    return out


def main():
    horizons = [int(a) for a in sys.argv[1:]] or [4, 8]
    fixture = json.loads(FIXTURE.read_text())
    model = fixture["model"]
    A = obj_array([dense(a) for a in model["A"]])
    B = obj_array([dense(b) for b in model["B"]])
    C = obj_array([np.asarray(c) for c in model["C"]])
    D = obj_array([np.asarray(d) for d in model["D"]])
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
