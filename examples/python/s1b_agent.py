"""S1b with ecaif.Agent as a pymdp script would run it: the paper's EC-AIF model (one joint
factor over 3375 states, 20 controls, target P5, reachable only through a handover), given as
dense numpy object arrays, no layout stated; the environment is the model's own deterministic B.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/s1b_agent.py [policy_len]

The only line that differs from a pymdp script is the import (pymdp would take more than 25
minutes per decision at policy_len 4, with 160,000 policies).
"""

import json
import pathlib
import sys
import time

import numpy as np

from ecaif import Agent  # instead of: from pymdp.agent import Agent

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


def load_model():
    """The fixture (a model file, docs/model-files.md) and its A, B, C, D as pymdp takes them:
    numpy object arrays of dense float64 arrays."""
    fixture = json.loads(FIXTURE.read_text())
    model = fixture["model"]
    A = obj_array([dense(a) for a in model["A"]])
    B = obj_array([dense(b) for b in model["B"]])  # 3375 x 3375 x 20, 1.8 GB dense
    C = obj_array([np.asarray(c) for c in model["C"]])
    D = obj_array([np.asarray(d) for d in model["D"]])
    return fixture, A, B, C, D


def main():
    policy_len = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    fixture, A, B, C, D = load_model()
    names = fixture["description"].split("controls: ")[1].split(", ")

    agent = Agent(A=A, B=B, C=C, D=D, policy_len=policy_len)
    print(f"policy_len {policy_len}: {agent.num_policies} policies, layout found in A: "
          f"{agent.components}")

    sizes = [a.shape[0] for a in A]  # modality m observes component m of the joint state
    target = int(np.argmax(C[2]))  # the object's preferred point
    obs = fixture["steps"][0]["obs"]  # UR5e hand, COBOTTA hand, object
    state = int(np.ravel_multi_index(obs, sizes))
    for t in range(10):
        start = time.perf_counter()
        agent.infer_states(obs)
        agent.infer_policies()
        action = agent.sample_action()
        elapsed = (time.perf_counter() - start) * 1e3
        u = int(action[0])
        state = int(np.argmax(B[0][:, state, u]))  # the world: B is deterministic
        obs = list(np.unravel_index(state, sizes))
        print(f"t={t}: {names[u]:<14} -> state values: hands {obs[0]:>2} {obs[1]:>2}, "
              f"object {obs[2]:>2} ({elapsed:.2f} ms to decide)")
        if obs[2] == target:
            print(f"the object is on the target (value {target}) after {t + 1} moves")
            break


if __name__ == "__main__":
    main()
