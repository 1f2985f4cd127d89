#!/usr/bin/env python3
"""Writes the inductive-planning fixtures of tests/testdata/inductive/ (no arguments).

pymdp.legacy 1.0.2 adds an inductive cost to the expected free energy when its Agent is given a
goal prior H: I = backwards_induction(H, B, threshold=ii_threshold, depth=ii_depth) and, for every
policy of the sophisticated search, G += calc_inductive_cost(qs, qs_pi, I). No release of pymdp
that ecaif was checked against ran these files: they are computed here, in plain Python (no numpy,
no pymdp), from the definitions that docs/method.md ("Sophisticated inference") and the comments
of core/sophisticated.h state, so that the C++ search is checked against a second, independent
implementation of the same rules:

- backwards induction: row 0 is H; row i is 1 where sum_s b[s', s] row_{i-1}[s] > 0.1, with
  b[s', s] = 1 when some control moves s to s' with probability above ii_threshold;
- inductive cost of a predicted belief p from a belief q: per factor, with s* the first argmax of
  q and i the first row of I holding exactly 1 at s*, r = max(i - 1, 0):
  log(1e-3) * sum_s (1 - I[r][s]) p[s];
- the sophisticated search of pymdp.legacy (gamma 1, per-modality information gain, outcome
  probability the product of the marginals, absolute prune thresholds, penalty, recursion).

Each file is one agent run: at each step the observation is the likeliest outcome of the true
state (the true state follows the chosen action through B), and the file records what the agent
computed, in the ecaif-aif-fixture/1 format with model.H and agent.ii_depth / ii_threshold.
The runs are chosen so that the best action's marginal leads the next by at least 0.01 at every
step (deterministic selection among near-ties would depend on rounding).
"""

import itertools
import json
import math
import os

EPS = 1e-16
INFO_THRESHOLD = math.exp(-16.0)


def softmax(x):
    top = max(x)
    e = [math.exp(v - top) for v in x]
    total = sum(e)
    return [v / total for v in e]


def log_stable(x):
    return [math.log(v + EPS) for v in x]


def column(a, s):
    """Column s of a likelihood a[o][s]."""
    return [row[s] for row in a]


def predict(b, u, q):
    """sum_s b[s'][s][u] q[s], one factor."""
    n = len(q)
    return [sum(b[t][s][u] * q[s] for s in range(n)) for t in range(n)]


def modality_info_gain(a, q):
    """spm_MDP_G with the one likelihood a over the states of q above exp(-16)."""
    kept = [s for s in range(len(q)) if q[s] > INFO_THRESHOLD]
    if not kept:
        return 0.0
    expected = 0.0
    qo = [0.0] * len(a)
    for s in kept:
        po = column(a, s)
        expected += q[s] * sum(p * math.log(p + INFO_THRESHOLD) for p in po)
        for o, p in enumerate(po):
            qo[o] += q[s] * p
    return expected - sum(v * math.log(v + EPS) for v in qo)


def backwards_induction(h, b, threshold, depth):
    n = len(h)
    controls = len(b[0][0])
    reach = [[1.0 if any(b[t][s][u] > threshold for u in range(controls)) else 0.0
              for s in range(n)] for t in range(n)]
    rows = [list(h)]
    for _ in range(1, depth):
        previous = rows[-1]
        rows.append([1.0 if sum(reach[t][s] * previous[s] for s in range(n)) > 0.1 else 0.0
                     for t in range(n)])
    return rows


def inductive_cost(q, p, rows, epsilon=1e-3):
    best = max(range(len(q)), key=lambda s: (q[s], -s))
    for i, row in enumerate(rows):
        if row[best] == 1.0:
            r = max(i - 1, 0)
            return sum((1.0 - rows[r][s]) * math.log(epsilon) * p[s] for s in range(len(p)))
    return 0.0


def posterior(model, obs, prior):
    """One factor: softmax(log(lik + 1e-16) + log(prior + 1e-16))."""
    n = len(prior)
    lik = [1.0] * n
    for a, o in zip(model["A"], obs):
        lik = [lik[s] * a[o][s] for s in range(n)]
    return softmax([x + y for x, y in zip(log_stable(lik), log_stable(prior))])


def search(model, agent, rows, q, n):
    """pymdp.legacy's sophisticated search of belief q at depth n; returns (q_pi, G)."""
    controls = len(model["B"][0][0])
    log_c = [log_stable(softmax(c)) for c in model["C"]]
    G, predicted, outcomes = [], [], []
    for u in range(controls):
        p = predict(model["B"], u, q)
        qo = [[sum(a[o][s] * p[s] for s in range(len(p))) for o in range(len(a))]
              for a in model["A"]]
        g = sum(sum(x * y for x, y in zip(qo[m], log_c[m])) for m in range(len(qo)))
        g += sum(modality_info_gain(a, p) for a in model["A"])
        if rows is not None:
            g += inductive_cost(q, p, rows)
        G.append(g)
        predicted.append(p)
        outcomes.append(qo)
    q_pi = softmax(G)
    if n < agent["si_horizon"] - 1:
        for u in range(controls):
            if q_pi[u] < agent["si_policy_prune_threshold"]:
                G[u] -= agent["si_prune_penalty"]
                continue
            qo = outcomes[u]
            for k in itertools.product(*[range(len(x)) for x in qo]):
                prob = 1.0
                for m, value in enumerate(k):
                    prob *= qo[m][value]
                if prob < agent["si_state_prune_threshold"]:
                    continue
                child = posterior(model, list(k), predicted[u])
                q_next, g_next = search(model, agent, rows, child, n + 1)
                G[u] += sum(x * y for x, y in zip(q_next, g_next)) * prob
    return softmax(G), G


def dense(array):
    """A nested list as {"shape", "data"} in C order."""
    shape = []
    level = array
    while isinstance(level, list):
        shape.append(len(level))
        level = level[0]
    data = []

    def walk(x):
        if isinstance(x, list):
            for y in x:
                walk(y)
        else:
            data.append(x)

    walk(array)
    return {"shape": shape, "data": data}


def run(name, description, model, agent, true_state, steps):
    rows = backwards_induction(model["H"], model["B"], agent["ii_threshold"], agent["ii_depth"])
    records = []
    q_prev, action = None, None
    state = true_state
    for _ in range(steps):
        obs = [max(range(len(a)), key=lambda o: (a[o][state], -o)) for a in model["A"]]
        prior = model["D"] if q_prev is None else predict(model["B"], action, q_prev)
        qs = posterior(model, obs, prior)
        q_pi, G = search(model, agent, rows, qs, 0)
        marginal = [v / sum(q_pi) for v in q_pi]
        probabilities = softmax([agent["alpha"] * math.log(v + EPS) for v in marginal])
        action = max(range(len(marginal)), key=lambda u: (marginal[u], -u))
        records.append({"obs": obs, "qs": [qs], "G": G, "q_pi": q_pi,
                        "action_marginals": [marginal],
                        "action_probabilities": [probabilities], "action": [action]})
        q_prev = qs
        state = max(range(len(qs)), key=lambda t: (model["B"][t][state][action], -t))
    controls = len(model["B"][0][0])
    return {
        "format": "ecaif-aif-fixture/1",
        "name": name,
        "description": description,
        "source": "tests/testdata/inductive/make_fixtures.py (plain Python from pymdp.legacy "
                  "1.0.2's definitions; not made by pymdp)",
        "model": {"A": [dense([[row[s] for s in range(len(row))] for row in a])
                        for a in model["A"]],
                  "B": [dense(model["B"])], "C": model["C"], "D": [model["D"]],
                  "E": None, "H": [model["H"]]},
        "agent": agent,
        "policies": [[[u]] for u in range(controls)],
        "steps": records,
    }


def chain_model(num_states, noise, goal):
    """A corridor: left / stay / right, clipped at the ends; a noisy position sensor and a
    noisy goal detector; no preference in C, the goal only in H."""
    n = num_states
    b = [[[0.0] * 3 for _ in range(n)] for _ in range(n)]
    for s in range(n):
        for u, step in enumerate((-1, 0, 1)):
            b[min(max(s + step, 0), n - 1)][s][u] = 1.0
    position = [[(1.0 - noise) if o == s else noise / (n - 1) for s in range(n)]
                for o in range(n)]
    detector = [[0.9 if (s == goal) == (o == 1) else 0.1 for s in range(n)] for o in range(2)]
    return {"A": [position, detector], "B": b, "C": [[0.0] * n, [0.0, 0.0]],
            "D": [1.0 / n] * n, "H": [1.0 if s == goal else 0.0 for s in range(n)]}


def main():
    folder = os.path.dirname(os.path.abspath(__file__))
    agent = {"policy_len": 1, "gamma": 16.0, "alpha": 16.0, "action_selection": "deterministic",
             "sophisticated": True, "si_horizon": 3, "si_policy_prune_threshold": 1.0 / 16.0,
             "si_state_prune_threshold": 1.0 / 16.0, "si_prune_penalty": 512.0,
             "ii_depth": 10, "ii_threshold": 1.0 / 16.0}
    fixtures = [
        ("si_inductive_chain_H3",
         "a 5-state corridor, goal 4 in H only (C flat), position sensor 80% right, start 0, "
         "4 steps; sophisticated inference at si_horizon 3 with inductive planning",
         chain_model(5, 0.2, 4), dict(agent), 0, 4),
        ("si_inductive_chain_H2_depth3",
         "a 6-state corridor, goal 5, position sensor 85% right, ii_depth 3 (the induction "
         "reaches 2 steps from the goal: no cost at the start), start 2, 3 steps, si_horizon 2",
         chain_model(6, 0.15, 5), dict(agent, si_horizon=2, ii_depth=3), 2, 3),
    ]
    for name, description, model, settings, start, steps in fixtures:
        with open(os.path.join(folder, name + ".json"), "w", encoding="utf-8") as out:
            json.dump(run(name, description, model, settings, start, steps), out, indent=None)
            out.write("\n")


if __name__ == "__main__":
    main()
