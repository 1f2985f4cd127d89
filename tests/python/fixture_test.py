"""ecaif.Agent driven as a pymdp script drives pymdp's Agent, on every pymdp 0.0.7.1 fixture:
qs, G, q_pi and the action of every step within 1e-9 (the action exactly), with pymdp's
shapes and dtypes, for both planners."""

import numpy as np
import pytest

import ecaif
from conftest import FIXTURE_NAMES, FIXTURES, agent_arguments, load

TOLERANCE = 1e-9


def run_like_pymdp(agent, steps):
    """Runs the pymdp loop over the fixture's steps; returns [(qs, q_pi, G, action,
    action_marginals)]."""
    results = []
    for step in steps:
        qs = agent.infer_states(step["obs"])
        q_pi, G = agent.infer_policies()
        action = agent.sample_action()
        results.append((qs, q_pi, G, action, agent.action_marginals))
    return results


@pytest.mark.parametrize("planner", ["tree", "enumerate"])
@pytest.mark.parametrize("name", FIXTURE_NAMES)
def test_reproduces_pymdp_step_by_step(name, planner):
    fixture, A, B, C, D, E = load(name)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, E=E, planner=planner, **agent_arguments(fixture))
    results = run_like_pymdp(agent, fixture["steps"])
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
    assert agent.curr_timestep == len(fixture["steps"])
    assert agent.prev_actions[-1] is agent.action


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
