"""ecaif.Agent driven as a pymdp script drives pymdp's Agent, on every pymdp fixture (0.0.7.1's,
with its learning loop for the learning files, and pymdp.legacy 1.0.2's sophisticated
inference): qs, G, q_pi and the action of every step within 1e-9 (the action exactly), and the
learned pA, pB, pD, A, B, D where the file has them, with pymdp's shapes and dtypes, for both
planners (tree and enumerate; for the SI files, the fast and the reference search)."""

import numpy as np
import pytest

import ecaif
from conftest import FIXTURE_NAMES, FIXTURES, agent_arguments, concentrations, dense, load

TOLERANCE = 1e-9


def run_like_pymdp(agent, steps, learned=None):
    """Runs the pymdp loop over the fixture's steps; returns [(qs, q_pi, G, action,
    action_marginals)]. With `learned` (a list), runs the file's learning_loop as well: per
    step infer_states, update_A if pA, update_B(qs_prev) from a trial's second step on if pB,
    infer_policies, sample_action; on new_trial first update_D(qs_first) if pD, then reset().
    Appends the step's learned arrays to `learned`, a dict of object arrays per step."""
    results = []
    qs_prev = qs_first = None
    for step in steps:
        values = {}
        if learned is not None and step.get("new_trial"):
            if agent.pD is not None:
                returned = agent.update_D(qs_first)
                assert returned is agent.pD
            agent.reset()
            qs_prev = None
            values["pD"], values["D"] = agent.pD, agent.D
        qs = agent.infer_states(step["obs"])
        if learned is not None:
            if qs_prev is None:
                qs_first = qs
            if agent.pA is not None:
                values["pA"] = agent.update_A(step["obs"])
                values["A"] = agent.A
            if agent.pB is not None:
                if qs_prev is not None:
                    values["pB"] = agent.update_B(qs_prev)
                values.setdefault("pB", agent.pB)
                values["B"] = agent.B
            qs_prev = qs
            learned.append(values)
        q_pi, G = agent.infer_policies()
        action = agent.sample_action()
        results.append((qs, q_pi, G, action, agent.action_marginals))
    return results


def planners_of(name):
    """The planner keyword arguments a fixture runs with: tree and enumerate, or for a
    sophisticated-inference file pymdp.legacy's search, fast and reference."""
    if name.startswith("si_"):
        return [{"si_reference": False}, {"si_reference": True}]
    return [{"planner": "tree"}, {"planner": "enumerate"}]


CASES = [(name, k) for name in FIXTURE_NAMES for k in range(2)]


def make_agent(name, **extra):
    """Returns (fixture, Agent) of fixture `name` with its arguments and concentrations."""
    fixture, A, B, C, D, E = load(name)
    pA, pB, pD = concentrations(name)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, E=E, pA=pA, pB=pB, pD=pD,
                        **agent_arguments(fixture), **extra)
    return fixture, agent


def assert_arrays(got, expected, shape_like, what):
    """Asserts that the object array `got` holds float64 arrays of `shape_like`'s shapes equal
    to `expected`'s (model-file arrays or plain lists) within TOLERANCE."""
    assert isinstance(got, np.ndarray) and got.dtype == object and len(got) == len(expected)
    for i, (g, e) in enumerate(zip(got, expected)):
        e = dense(e) if isinstance(e, dict) else np.asarray(e, dtype=np.float64)
        assert g.dtype == np.float64 and g.shape == shape_like[i].shape == e.shape, what
        np.testing.assert_allclose(g, e, rtol=0, atol=TOLERANCE, err_msg=f"{what}[{i}]")


@pytest.mark.parametrize("name, planner", CASES)
def test_reproduces_pymdp_step_by_step(name, planner):
    fixture, agent = make_agent(name, **planners_of(name)[planner])
    A, B, D = load(name)[1], load(name)[2], load(name)[4]
    learns = "learning_loop" in fixture
    learned = [] if learns else None
    results = run_like_pymdp(agent, fixture["steps"], learned)
    assert len(results) == len(fixture["steps"]) > 0
    for k, (step, (qs, q_pi, G, action, marginals)) in enumerate(zip(fixture["steps"], results)):
        # pymdp's types: qs an object array of per-factor vectors, q_pi and G 1-D float64,
        # the action a float64 vector with one control per factor
        assert isinstance(qs, np.ndarray) and qs.dtype == object and qs.shape == (len(B),)
        for f, expected in enumerate(step["qs"]):
            assert qs[f].dtype == np.float64 and qs[f].shape == (len(expected),)
            np.testing.assert_allclose(qs[f], expected, rtol=0, atol=TOLERANCE,
                                       err_msg=f"step {k} qs[{f}]")
        for got, key in ((G, "G"), (q_pi, "q_pi")):
            assert got.dtype == np.float64 and got.shape == (len(step[key]),)
            np.testing.assert_allclose(got, step[key], rtol=0, atol=TOLERANCE,
                                       err_msg=f"step {k} {key}")
        assert action.dtype == np.float64 and action.shape == (len(B),)
        assert action.tolist() == [float(a) for a in step["action"]], f"step {k}"
        for f, expected in enumerate(step["action_marginals"]):
            np.testing.assert_allclose(marginals[f], expected, rtol=0,
                                       atol=TOLERANCE, err_msg=f"step {k} marginals[{f}]")
        if learns:
            for key, like in (("pA", A), ("A", A), ("pB", B), ("B", B), ("pD", D), ("D", D)):
                if key in step:
                    assert key in learned[k], f"step {k} {key}"
                    assert_arrays(learned[k][key], step[key], like, f"step {k} {key}")
    if learns:
        # every learned array the file holds was compared, and learning changed something
        assert any("pA" in s or "pB" in s for s in fixture["steps"])
    # reset() sets the time to 0 at the last trial's start
    starts = [0] + [k for k, s in enumerate(fixture["steps"]) if s.get("new_trial")]
    assert agent.curr_timestep == len(fixture["steps"]) - starts[-1]
    assert agent.prev_actions[-1] is agent.action


def test_the_learning_fixtures_learn_what_their_loop_says():
    # the learning files cover A, B and D, a subset of modalities and factors, several trials
    # and the parameter information gain
    names = [n for n in FIXTURE_NAMES if "learning_loop" in load(n)[0]]
    assert len(names) >= 3
    assert any(load(n)[0]["agent"].get("use_param_info_gain") for n in names)
    assert any(load(n)[0]["agent"].get("factors_to_learn") != "all" for n in names)
    assert any(concentrations(n)[2] is not None for n in names)


@pytest.mark.parametrize("name", FIXTURE_NAMES)
def test_attributes_have_pymdps_shapes(name):
    fixture, A, B, C, D, E = load(name)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, E=E, **agent_arguments(fixture))
    assert agent.num_obs == [a.shape[0] for a in A]
    assert agent.num_states == [b.shape[0] for b in B]
    assert agent.num_controls == [b.shape[2] for b in B]
    assert agent.num_modalities == len(A) and agent.num_factors == len(B)
    assert agent.control_fac_idx == [f for f, n in enumerate(agent.num_controls) if n > 1]
    assert agent.action is None and agent.prev_actions is None
    # before any step qs is uniform, and the policies are construct_policies'
    for f, n in enumerate(agent.num_states):
        np.testing.assert_array_equal(agent.qs[f], np.full(n, 1.0 / n))
    policies = agent.policies
    assert len(policies) == len(fixture["policies"])
    for p, expected in zip(policies, fixture["policies"]):
        assert p.dtype == np.int64 and p.shape == np.asarray(expected).shape
        np.testing.assert_array_equal(p, expected)
    assert agent.E.shape == (len(policies),)
    np.testing.assert_allclose(agent.E.sum(), 1.0)


def test_the_model_file_path_gives_the_same_numbers():
    # Agent.from_model_file reads the world model sparse, with its layout found in A
    agent, steps = ecaif.Agent.from_model_file(
        FIXTURES / "world_ecaif_P5_L1_noisyA.json")
    assert agent.components == [15, 15, 15]
    results = run_like_pymdp(agent, steps)
    for k, (step, (qs, q_pi, G, action, _)) in enumerate(zip(steps, results)):
        np.testing.assert_allclose(qs[0], step["qs"][0], rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(G, step["G"], rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(q_pi, step["q_pi"], rtol=0, atol=TOLERANCE)
        assert action.astype(int).tolist() == step["action"], f"step {k}"


def test_the_search_in_depth_cuts_its_nodes_on_auto():
    # planner "si" on the paper's noisy world model: prune_mass "auto" is the core's 0.001,
    # 0 the exact search; pymdp's search and the classic planners stay exact on auto
    agent, steps = ecaif.Agent.from_model_file(
        FIXTURES / "world_ecaif_P5_L1_noisyA.json", planner="si", si_horizon=2)
    assert agent.prune_mass == "auto" and agent.planner_prune_mass() == 0.001
    agent.infer_states(steps[0]["obs"])
    q_auto, _ = agent.infer_policies()
    agent.prune_mass = 0.001
    q_cut, _ = agent.infer_policies()
    np.testing.assert_array_equal(q_auto, q_cut)
    agent.prune_mass = 0.0
    q_exact, _ = agent.infer_policies()
    assert not np.array_equal(q_exact, q_cut)
    assert np.argmax(q_exact) == np.argmax(q_cut)
    np.testing.assert_allclose(q_exact, q_cut, rtol=0, atol=0.05)
    for planner in ("tree", "si_pymdp"):
        other, _ = ecaif.Agent.from_model_file(
            FIXTURES / "world_ecaif_P5_L1_noisyA.json", planner=planner)
        assert other.planner_prune_mass() == 0.0
