#!/usr/bin/env python3
"""Writes masked_1f_3trials.json: a learning file whose expected values come from the learning
rules of docs/model-files.md ("Learning"), computed here in plain Python, independently of the
C++ core. Unlike the pymdp files (whose arrays have no zeros), its A, B and pD hold zeros, so it
checks that counts never land where an array is 0. One hidden-state factor (4 states, 2
controls), two modalities (3 and 2 outcomes); 3 trials of 3 steps; the actions taken are given
by the file (steps[k].action), so no policy inference is needed to derive the values.

Run: python3 tests/testdata/learning/make_masked_fixture.py > tests/testdata/learning/masked_1f_3trials.json
"""

import json
import math

LR_PA, LR_PB, LR_PD = 0.5, 2.0, 1.5
MODALITIES_TO_LEARN = [0]  # modality 1 keeps its counts (and is renormalised all the same)

# concentrations, [row][column]; zeros where the arrays are 0
PA = [
    [[3.0, 0.0, 1.0, 0.5], [1.0, 2.0, 0.0, 0.5], [0.0, 1.0, 2.0, 1.0]],
    [[2.0, 1.0, 0.0, 1.0], [1.0, 1.0, 3.0, 1.0]],
]
PB = [  # PB[u][s'][s]
    [[2.0, 0.0, 0.0, 1.0], [1.0, 3.0, 0.0, 0.0], [0.0, 1.0, 2.0, 0.0], [0.0, 0.0, 1.0, 2.0]],
    [[1.0, 1.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0], [1.0, 0.0, 0.0, 1.0]],
]
PD = [2.0, 1.0, 0.0, 1.0]
C = [[0.0, 1.0, 0.5], [0.5, 0.0]]
# (observation, action taken after the step) per step; None starts a new trial before it
TRIALS = [
    [([0, 0], 1), ([1, 1], 0), ([2, 1], 1)],
    [([2, 0], 0), ([0, 1], 1), ([1, 1], 1)],
    [([1, 0], 1), ([2, 1], 0), ([0, 0], 0)],
]


def normalise_columns(p):
    rows, cols = len(p), len(p[0])
    out = [[0.0] * cols for _ in range(rows)]
    for c in range(cols):
        total = 0.0
        for r in range(rows):
            total += p[r][c]
        for r in range(rows):
            out[r][c] = p[r][c] / total
    return out


def normalise(v):
    total = 0.0
    for x in v:
        total += x
    return [x / total for x in v]


def infer(a_arrays, obs, prior):
    # one factor: softmax(log(likelihood + 1e-16) + log(prior + 1e-16))
    n = len(prior)
    lik = [1.0] * n
    for m, a in enumerate(a_arrays):
        lik = [lik[s] * a[obs[m]][s] for s in range(n)]
    x = [math.log(lik[s] + 1e-16) + math.log(prior[s] + 1e-16) for s in range(n)]
    top = max(x)
    e = [math.exp(v - top) for v in x]
    total = sum(e)
    return [v / total for v in e]


def dense(array):
    shape = [len(array), len(array[0])]
    return {"shape": shape, "data": [x for row in array for x in row]}


def dense_b(pb):
    # [s'][s][u]
    n, controls = len(pb[0]), len(pb)
    data = [pb[u][r][c] for r in range(n) for c in range(n) for u in range(controls)]
    return {"shape": [n, n, controls], "data": data}


def main():
    pa = [[row[:] for row in p] for p in PA]
    pb = [[row[:] for row in p] for p in PB]
    pd = PD[:]
    a_arrays = [normalise_columns(p) for p in pa]
    b_arrays = [normalise_columns(p) for p in pb]
    d = normalise(pd)
    n = len(pd)
    model = {
        "A": [dense(a) for a in a_arrays], "B": [dense_b(b_arrays)], "C": C, "D": [d], "E": None,
        "pA": [dense(p) for p in pa], "pB": [dense_b(pb)], "pD": [pd[:]],
    }
    steps = []
    qs_prev = None
    qs_first = None
    action = None
    for trial, plan in enumerate(TRIALS):
        new_trial = trial > 0
        if new_trial:
            # update_D(qs_first), then reset(): uniform posterior, last action kept
            pd = [pd[s] + LR_PD * qs_first[s] if pd[s] > 0 else pd[s] for s in range(n)]
            d = normalise(pd)
            qs_prev = [1.0 / n] * n
        for t, (obs, taken) in enumerate(plan):
            if qs_prev is None:
                prior = d
            else:
                prior = [sum(b_arrays[action][r][c] * qs_prev[c] for c in range(n))
                         for r in range(n)]
            qs = infer(a_arrays, obs, prior)
            # update_A(obs): masked where A is 0, learned modalities only
            for m in MODALITIES_TO_LEARN:
                o = obs[m]
                for s in range(n):
                    if a_arrays[m][o][s] > 0:
                        pa[m][o][s] += LR_PA * qs[s]
            a_arrays = [normalise_columns(p) for p in pa]
            # update_B(qs_prev) from the second step of a trial on, under the last action
            if t > 0:
                for r in range(n):
                    for c in range(n):
                        if b_arrays[action][r][c] > 0:
                            pb[action][r][c] += LR_PB * (qs[r] * qs_prev[c])
                b_arrays = [normalise_columns(p) for p in pb]
            if t == 0:
                qs_first = qs
            step = {"obs": obs, "qs": [qs], "action": [taken],
                    "pA": [dense(p) for p in pa], "A": [dense(a) for a in a_arrays],
                    "pB": [dense_b(pb)], "B": [dense_b(b_arrays)]}
            if new_trial and t == 0:
                step = {"new_trial": True, "pD": [pd[:]], "D": [d[:]], **step}
            steps.append(step)
            qs_prev = qs
            action = taken
    out = {
        "format": "ecaif-aif-fixture/1",
        "name": "masked_1f_3trials",
        "description": "A, B and pD with zeros; values derived from the learning rules in plain "
                       "Python; the actions taken are given",
        "source": "tests/testdata/learning/make_masked_fixture.py",
        "model": model,
        "agent": {"policy_len": 1, "lr_pA": LR_PA, "lr_pB": LR_PB, "lr_pD": LR_PD,
                  "modalities_to_learn": MODALITIES_TO_LEARN, "factors_to_learn": "all"},
        "learning_loop": {
            "step": ["infer_states(obs)", "update_A(obs) if model.pA",
                     "update_B(qs_prev) if model.pB, from the second step of a trial on",
                     "infer_policies()", "sample_action()"],
            "new_trial": ["update_D(qs_first) if model.pD", "reset()"]},
        "steps": steps,
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
