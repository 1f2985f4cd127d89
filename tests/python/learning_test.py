"""ecaif.Agent's parameter learning (pymdp 0.0.7.1's pA, pB, pD and update_A, update_B,
update_D) and sophisticated inference (pymdp.legacy 1.0.2's arguments, the in-depth planner
"si", inductive planning): the behaviours the fixture test does not pin down on its own."""

import pathlib

import numpy as np
import pytest

import ecaif
from conftest import FIXTURES, agent_arguments, concentrations, dense, load, obj_array

INDUCTIVE = pathlib.Path(__file__).resolve().parents[1] / "testdata" / "inductive"


def learner(name="learn_random_2f_ABD_2trials", **extra):
    """Returns (fixture, Agent) of a learning fixture with its concentrations."""
    fixture, A, B, C, D, E = load(name)
    pA, pB, pD = concentrations(name)
    arguments = agent_arguments(fixture)
    arguments.update(extra)
    return fixture, ecaif.Agent(A=A, B=B, C=C, D=D, E=E, pA=pA, pB=pB, pD=pD, **arguments)


def test_update_A_adds_the_masked_counts_and_renormalises_every_modality():
    fixture, agent = learner(lr_pA=0.5)
    pA_before = [p.copy() for p in agent.pA]
    given = concentrations("learn_random_2f_ABD_2trials")[0]
    obs = fixture["steps"][0]["obs"]
    qs = agent.infer_states(obs)
    returned = agent.update_A(obs)
    assert returned is agent.pA
    joint = np.einsum("i,j->ij", qs[0], qs[1])
    for m, p in enumerate(agent.pA):
        expected = pA_before[m].copy()
        expected[obs[m]] += 0.5 * joint * (pA_before[m][obs[m]] > 0)
        np.testing.assert_allclose(p, expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(agent.A[m], p / p.sum(axis=0), rtol=0, atol=1e-12)
        assert np.abs(p - pA_before[m]).max() > 1e-3
    # the caller's arrays are not changed (pymdp deep-copies them too)
    for m, p in enumerate(given):
        np.testing.assert_array_equal(p, pA_before[m])


def test_modalities_and_factors_to_learn_select_what_changes():
    fixture, agent = learner("learn_random_3f_subsets_3trials")
    pA0, pB0, pD0 = ([p.copy() for p in x] for x in (agent.pA, agent.pB, agent.pD))
    steps = fixture["steps"]
    qs_first = agent.infer_states(steps[0]["obs"])
    agent.update_A(steps[0]["obs"])
    agent.infer_policies()
    agent.sample_action()
    agent.infer_states(steps[1]["obs"])
    agent.update_B(qs_first)
    agent.update_D(qs_first)
    # modalities_to_learn [1], factors_to_learn [0, 1]: the rest keep their concentrations
    changed_A = [not np.array_equal(p, p0) for p, p0 in zip(agent.pA, pA0)]
    changed_B = [not np.array_equal(p, p0) for p, p0 in zip(agent.pB, pB0)]
    changed_D = [not np.array_equal(p, p0) for p, p0 in zip(agent.pD, pD0)]
    assert changed_A == [m == 1 for m in range(len(pA0))]
    assert changed_B == [f in (0, 1) for f in range(len(pB0))]
    assert changed_D == [f in (0, 1) for f in range(len(pD0))]
    # D follows pD for every factor
    for f, p in enumerate(agent.pD):
        np.testing.assert_allclose(agent.D[f], p / p.sum(), rtol=0, atol=1e-15)


def test_update_B_learns_the_slice_of_the_last_action_only():
    fixture, agent = learner()
    steps = fixture["steps"]
    qs_prev = agent.infer_states(steps[0]["obs"])
    agent.infer_policies()
    action = agent.sample_action().astype(int)
    pB0 = [p.copy() for p in agent.pB]
    with pytest.raises(ValueError, match="qs_prev"):
        agent.update_B([q[:1] for q in qs_prev])
    agent.infer_states(steps[1]["obs"])
    agent.update_B(qs_prev)
    for f, (p, p0) in enumerate(zip(agent.pB, pB0)):
        for u in range(p.shape[2]):
            same = np.array_equal(p[:, :, u], p0[:, :, u])
            assert same == (u != action[f]), f"factor {f} control {u}"
        np.testing.assert_allclose(agent.B[f], p / p.sum(axis=0), rtol=0, atol=1e-15)


def test_update_B_before_any_action_raises():
    fixture, agent = learner()
    qs = agent.infer_states(fixture["steps"][0]["obs"])
    with pytest.raises(ValueError, match="action"):
        agent.update_B(qs)


def test_update_D_takes_qs_hist_first_with_save_belief_hist():
    fixture, explicit = learner()
    _, from_hist = learner(save_belief_hist=True)
    with pytest.raises(ValueError, match="qs_t0"):
        explicit.update_D()
    first = explicit.infer_states(fixture["steps"][0]["obs"])
    for step in fixture["steps"][:2]:
        from_hist.infer_states(step["obs"])
    assert len(from_hist.qs_hist) == 2
    np.testing.assert_array_equal(from_hist.qs_hist[0][0], first[0])
    expected = explicit.update_D(first)
    got = from_hist.update_D()
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(g, e)


def test_the_learned_model_is_the_one_inference_and_planning_use():
    # after learning, a fresh agent made from the learned pA and pB (A = norm(pA)) and the same
    # last action decides exactly as the learner does
    fixture, agent = learner("learn_random_2f_AB_infogain")
    steps = fixture["steps"]
    agent.infer_states(steps[0]["obs"])
    agent.update_A(steps[0]["obs"])
    agent.infer_policies()
    agent.sample_action()
    _, A, B, C, D, E = load("learn_random_2f_AB_infogain")
    fresh = ecaif.Agent(A=agent.A, B=agent.B, C=C, D=D, pA=agent.pA, pB=agent.pB,
                        **agent_arguments(fixture))
    fresh.action, fresh.qs = agent.action, agent.qs
    for a in (agent, fresh):
        a.infer_states(steps[1]["obs"])
    q_learned, G_learned = agent.infer_policies()
    q_fresh, G_fresh = fresh.infer_policies()
    np.testing.assert_allclose(G_fresh, G_learned, rtol=0, atol=1e-12)
    # and the initial model gives other numbers: the update mattered
    initial = ecaif.Agent(A=A, B=B, C=C, D=D, pA=concentrations(fixture["name"])[0],
                          pB=concentrations(fixture["name"])[1], **agent_arguments(fixture))
    initial.action, initial.qs = agent.action, obj_array([q.copy() for q in agent.qs])
    assert np.abs(initial.infer_policies()[1] - G_learned).max() > 1e-6


def test_the_parameter_information_gain_counts_only_with_concentrations():
    fixture, A, B, C, D, E = load("learn_random_2f_AB_infogain")
    pA, pB, _ = concentrations("learn_random_2f_AB_infogain")
    arguments = agent_arguments(fixture)
    obs = fixture["steps"][0]["obs"]
    G = {}
    for label, extra in (("with", {"pA": pA, "pB": pB}),
                         ("without", {"pA": pA, "pB": pB, "use_param_info_gain": False}),
                         ("no_concentrations", {})):
        agent = ecaif.Agent(A=A, B=B, C=C, D=D, **{**arguments, **extra})
        agent.infer_states(obs)
        G[label] = agent.infer_policies()[1]
    assert np.abs(G["with"] - G["without"]).max() > 1e-3
    # use_param_info_gain with neither pA nor pB adds nothing, as in pymdp
    np.testing.assert_array_equal(G["no_concentrations"], G["without"])
    # and after the step's update_A, G is pymdp's
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, pA=pA, pB=pB, **arguments)
    agent.infer_states(obs)
    agent.update_A(obs)
    np.testing.assert_allclose(agent.infer_policies()[1], fixture["steps"][0]["G"], rtol=0,
                               atol=1e-9)


def test_concentrations_that_do_not_fit_their_array_raise_naming_them():
    fixture, A, B, C, D, E = load("learn_random_2f_ABD_2trials")
    pA, pB, pD = concentrations("learn_random_2f_ABD_2trials")
    off = [p.copy() for p in pA]
    off[1][0] *= 3.0  # A is no longer norm(pA)
    with pytest.raises(ValueError, match=r"pA\[1\]"):
        ecaif.Agent(A=A, B=B, pA=off)
    with pytest.raises(ValueError, match="pB"):
        ecaif.Agent(A=A, B=B, pB=[pB[0]])
    with pytest.raises(ValueError, match=r"pB\[0\]"):
        ecaif.Agent(A=A, B=B, pB=[pB[0][:, :, :1], pB[1]])
    with pytest.raises(ValueError, match="pD"):
        ecaif.Agent(A=A, B=B, D=D, pD=[2.0 * pD[0] + 1.0, pD[1]])
    agent = ecaif.Agent(A=A, B=B)
    for name in ("A", "B", "pA", "pB"):
        with pytest.raises(ValueError, match=name):
            setattr(agent, name, A)  # the model is fixed at construction
    # without D, pD gives it
    agent = ecaif.Agent(A=A, B=B, pD=pD)
    np.testing.assert_allclose(agent.D[0], pD[0] / pD[0].sum())


def test_from_model_file_reads_the_learning_and_sophisticated_arguments():
    agent, steps = ecaif.Agent.from_model_file(FIXTURES / "learn_random_3f_subsets_3trials.json")
    assert (agent.lr_pA, agent.lr_pB, agent.lr_pD) == (1.5, 0.7, 0.5)
    assert agent.modalities_to_learn == [1] and agent.factors_to_learn == [0, 1]
    assert [bool(s.get("new_trial")) for s in steps] == [k in (3, 6) for k in range(len(steps))]
    fixture = load("learn_random_3f_subsets_3trials")[0]
    for got, expected in zip(agent.pA, fixture["model"]["pA"]):
        np.testing.assert_array_equal(got, dense(expected))
    obs = steps[0]["obs"]
    agent.infer_states(obs)
    agent.update_A(obs)
    np.testing.assert_allclose(agent.pA[1], dense(fixture["steps"][0]["pA"][1]), rtol=0,
                               atol=1e-9)
    si, si_steps = ecaif.Agent.from_model_file(FIXTURES / "si_tmaze_H3.json")
    assert si.sophisticated and si.si_horizon == 3
    for step in si_steps:
        si.infer_states(step["obs"])
        q_pi, G = si.infer_policies()
        si.sample_action()
        np.testing.assert_allclose(G, step["G"], rtol=0, atol=1e-9)


def sophisticated_run(name, **extra):
    """Returns the (G, action) of every step of an SI fixture run with `extra` arguments."""
    fixture, A, B, C, D, E = load(name)
    arguments = {**agent_arguments(fixture), **extra}
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, E=E, **arguments)
    out = []
    for step in fixture["steps"]:
        agent.infer_states(step["obs"])
        _, G = agent.infer_policies()
        out.append((G, agent.sample_action().tolist()))
    return out


def test_the_in_depth_search_at_gamma_1_keeping_every_policy_is_pymdps_unpruned_one():
    pymdp = sophisticated_run("si_tmaze_H3", si_policy_prune_threshold=0.0)
    in_depth = sophisticated_run("si_tmaze_H3", sophisticated=False, planner="si", gamma=1.0,
                                 si_window=np.inf)
    for (G_p, a_p), (G_i, a_i) in zip(pymdp, in_depth):
        np.testing.assert_allclose(G_i, G_p, rtol=0, atol=1e-9)
        assert a_i == a_p
    # at the agent's gamma 16 with the default window the search prunes differently
    default = sophisticated_run("si_tmaze_H3", planner="si")
    assert max(np.abs(G_d - G_p).max() for (G_d, _), (G_p, _) in zip(default, pymdp)) > 1e-3
    # and the classic planner is another thing again (sophisticated off)
    classic = sophisticated_run("si_tmaze_H3", sophisticated=False)
    assert max(np.abs(G_c - G_p).max() for (G_c, _), (G_p, _) in zip(classic, pymdp)) > 1e-3


@pytest.mark.parametrize("name", ["si_inductive_chain_H3", "si_inductive_chain_H2_depth3"])
@pytest.mark.parametrize("reference", [False, True])
def test_inductive_planning_reproduces_its_fixtures(name, reference):
    import json
    with open(INDUCTIVE / f"{name}.json") as f:
        fixture = json.load(f)
    model = fixture["model"]
    A = obj_array([dense(a) for a in model["A"]])
    B = obj_array([dense(b) for b in model["B"]])
    H = [np.asarray(h, dtype=np.float64) for h in model["H"]]
    arguments = agent_arguments(fixture)
    agent = ecaif.Agent(A=A, B=B, C=model["C"], D=model["D"], H=H, si_reference=reference,
                        **arguments)
    depth = arguments.get("ii_depth", 10)
    assert [i.shape for i in agent.I] == [(depth, len(h)) for h in H]
    np.testing.assert_array_equal(agent.I[0][0], H[0])
    for k, step in enumerate(fixture["steps"]):
        qs = agent.infer_states(step["obs"])
        q_pi, G = agent.infer_policies()
        action = agent.sample_action()
        np.testing.assert_allclose(qs[0], step["qs"][0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(G, step["G"], rtol=0, atol=1e-9, err_msg=f"step {k}")
        np.testing.assert_allclose(q_pi, step["q_pi"], rtol=0, atol=1e-9)
        assert action.tolist() == [float(a) for a in step["action"]]
    # the model-file path reads H into I and gives the same first G
    from_file, steps = ecaif.Agent.from_model_file(INDUCTIVE / f"{name}.json")
    for got, expected in zip(from_file.I, agent.I):
        np.testing.assert_array_equal(got, expected)
    from_file.infer_states(steps[0]["obs"])
    np.testing.assert_allclose(from_file.infer_policies()[1], fixture["steps"][0]["G"],
                               rtol=0, atol=1e-9)


def test_a_missing_observation_teaches_its_modality_nothing():
    fixture, agent = learner()
    obs = list(fixture["steps"][0]["obs"])
    obs[0] = None
    before = [p.copy() for p in agent.pA]
    agent.infer_states(obs)
    agent.update_A(obs)
    np.testing.assert_array_equal(agent.pA[0], before[0])
    assert not np.array_equal(agent.pA[1], before[1])
