"""ecaif.Agent's arguments and pymdp's behaviours: the input forms pymdp accepts give identical
results, what the core does not support raises ValueError naming it, the inert arguments are
accepted, and pymdp's quirks (the prior after reset, ignored inference_params, numpy's global
RNG for stochastic selection, sampling_mode "full") hold."""

import warnings

import numpy as np
import pytest

import ecaif
from conftest import agent_arguments, load


def decisions(agent, steps):
    """Runs the pymdp loop; returns every step's (qs, q_pi, G, action) as plain lists."""
    out = []
    for step in steps:
        qs = agent.infer_states(step["obs"])
        q_pi, G = agent.infer_policies()
        action = agent.sample_action()
        out.append(([q.tolist() for q in qs], q_pi.tolist(), G.tolist(), action.tolist()))
    return out


@pytest.mark.parametrize("name", ["tmaze_L2", "random_3f_L2", "random_1f_L2"])
def test_object_arrays_lists_and_tuples_give_identical_results(name):
    fixture, A, B, C, D, E = load(name)
    options = agent_arguments(fixture)
    reference = decisions(ecaif.Agent(A=A, B=B, C=C, D=D, E=E, **options), fixture["steps"])
    as_lists = ecaif.Agent(A=list(A), B=list(B), C=list(C), D=list(D), **options)
    assert decisions(as_lists, fixture["steps"]) == reference
    as_tuples = ecaif.Agent(tuple(A), tuple(B), tuple(C), tuple(D), **options)
    assert decisions(as_tuples, fixture["steps"]) == reference
    # observations as lists, tuples or numpy arrays of ints
    as_arrays = ecaif.Agent(A=A, B=B, C=C, D=D, **options)
    steps = [{"obs": np.asarray(s["obs"], dtype=np.int64)} for s in fixture["steps"]]
    assert decisions(as_arrays, steps) == reference


def test_a_single_ndarray_stands_for_one_modality_or_factor():
    fixture, A, B, C, D, E = load("random_1f_L2")
    options = agent_arguments(fixture)
    reference = decisions(ecaif.Agent(A=A, B=B, C=C, D=D, **options), fixture["steps"])
    single = ecaif.Agent(A=A[0], B=B[0], C=C[0], D=D[0], **options)
    assert single.num_modalities == 1 and single.num_factors == 1
    assert decisions(single, fixture["steps"]) == reference
    # and an int observation for the one modality
    ints = ecaif.Agent(A=A[0], B=B[0], C=C[0], D=D[0], **options)
    assert decisions(ints, [{"obs": s["obs"][0]} for s in fixture["steps"]]) == reference


def test_defaults_are_pymdps():
    fixture, A, B, C, D, E = load("tmaze_L2")
    agent = ecaif.Agent(A=A, B=B)
    assert (agent.policy_len, agent.gamma, agent.alpha) == (1, 16.0, 16.0)
    assert agent.action_selection == "deterministic" and agent.sampling_mode == "marginal"
    assert agent.inference_algo == "VANILLA"
    assert agent.inference_params == {"num_iter": 10, "dF": 1.0, "dF_tol": 0.001}
    assert agent.use_utility and agent.use_states_info_gain and not agent.use_param_info_gain
    # C zero and D uniform when not given
    for m, n in enumerate(agent.num_obs):
        np.testing.assert_array_equal(agent.C[m], np.zeros(n))
    for f, n in enumerate(agent.num_states):
        np.testing.assert_array_equal(agent.D[f], np.full(n, 1.0 / n))
    assert len(agent.policies) == 4 * 1  # B's controls [4, 1], one step


@pytest.mark.parametrize(
    "arguments, named",
    [
        ({"inference_algo": "MMP"}, "inference_algo"),
        ({"inference_algo": "VMP"}, "inference_algo"),
        ({"sophisticated": True, "policy_len": 2}, "policy_len"),
        ({"planner": "si", "policy_len": 2}, "policy_len"),
        ({"H": [np.ones(4) / 4, np.ones(1)]}, "H: inductive planning"),
        ({"si_horizon": 0, "sophisticated": True}, "si_horizon"),
        ({"si_state_prune_threshold": 1.5}, "si_state_prune_threshold"),
        ({"si_prune_penalty": -1.0}, "si_prune_penalty"),
        ({"si_window": 0.5, "planner": "si"}, "si_window"),
        ({"prune_mass": 1.0, "planner": "si"}, "prune_mass"),
        ({"prune_mass": "exact"}, "prune_mass"),
        ({"modalities_to_learn": [3]}, "modalities_to_learn"),
        ({"factors_to_learn": "some"}, "factors_to_learn"),
        ({"lr_pB": -0.5}, "lr_pB"),
        ({"action_selection": "softmax"}, "action_selection"),
        ({"sampling_mode": "posterior"}, "sampling_mode"),
        ({"planner": "beam"}, "planner"),
        ({"num_controls": [3, 1]}, "num_controls"),
        ({"control_fac_idx": [1]}, "control_fac_idx"),
        ({"control_fac_idx": [5]}, "control_fac_idx"),
        ({"E": np.ones(3) / 3}, "E"),
        ({"E": np.array([0.5, 0.5, 0.0, 0.0])}, "E"),
        ({"components": [3, 3]}, "layout"),
    ],
)
def test_unsupported_arguments_raise_value_error_naming_them(arguments, named):
    fixture, A, B, C, D, E = load("tmaze_L2")
    with pytest.raises(ValueError, match=named):
        ecaif.Agent(A=A, B=B, C=C, D=D, **arguments)


def test_learning_methods_raise_value_error_without_their_concentrations():
    fixture, A, B, C, D, E = load("tmaze_L2")
    agent = ecaif.Agent(A=A, B=B)
    agent.infer_states([0, 0, 0])
    for method, argument, named in ((agent.update_A, [0, 0, 0], "pA"),
                                    (agent.update_B, agent.qs, "pB"),
                                    (agent.update_D, agent.qs, "pD")):
        with pytest.raises(ValueError, match=named):
            method(argument)
    assert agent.pA is None and agent.pB is None and agent.pD is None


def test_model_errors_raise_value_error_naming_the_array():
    fixture, A, B, C, D, E = load("tmaze_L2")
    bad_A = [a.copy() for a in A]
    bad_A[1][0, 0, 0] += 0.5  # a column summing to 1.5
    with pytest.raises(ValueError, match=r"A\[1\]"):
        ecaif.Agent(A=bad_A, B=B)
    with pytest.raises(ValueError, match=r"C\[0\]"):
        ecaif.Agent(A=A, B=B, C=[np.zeros((4, 3)), C[1], C[2]])  # time-dependent C
    with pytest.raises(ValueError, match=r"B\[0\]"):
        ecaif.Agent(A=A, B=[B[0][:, :, 0], B[1]])
    with pytest.raises(ValueError, match="D"):
        ecaif.Agent(A=A, B=B, D=[np.ones(4), D[1]])
    agent = ecaif.Agent(A=A, B=B)
    with pytest.raises(ValueError, match="observation"):
        agent.infer_states([0, 0])
    with pytest.raises(ValueError):
        agent.infer_states([0, 0, 7])
    with pytest.raises(ValueError, match="distr_obs"):
        agent.infer_states([0, 0, 0], distr_obs=True)


def test_custom_policies_are_refused_but_the_full_list_is_accepted():
    fixture, A, B, C, D, E = load("tmaze_L2")
    full = ecaif.Agent(A=A, B=B, policy_len=2).policies
    # the full list gives its horizon, whatever policy_len says (as in pymdp)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, policies=full)
    reference = ecaif.Agent(A=A, B=B, C=C, D=D, policy_len=2)
    assert decisions(agent, fixture["steps"]) == decisions(reference, fixture["steps"])
    with pytest.raises(ValueError, match="policies"):
        ecaif.Agent(A=A, B=B, policies=full[:5])
    with pytest.raises(ValueError, match="policies"):
        ecaif.Agent(A=A, B=B, policies=full[::-1])


def test_inert_arguments_are_accepted_and_inference_params_ignored():
    # the fixture was made with inference_params num_iter 30 and dF_tol 1e-6, which pymdp's
    # Agent ignores: its numbers are those of 10 iterations, reproduced by fixture_test.py
    fixture, A, B, C, D, E = load("random_3f_L1_manyiter")
    reference = decisions(ecaif.Agent(A=A, B=B, C=C, D=D), fixture["steps"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        agent = ecaif.Agent(A=A, B=B, C=C, D=D, inference_params={"num_iter": 30,
                                                                   "dF_tol": 1e-6},
                            use_BMA=False, policy_sep_prior=True, save_belief_hist=True,
                            modalities_to_learn=[0], factors_to_learn=[1], lr_pD=0.1,
                            inference_horizon=3)
    assert decisions(agent, fixture["steps"]) == reference
    assert agent.inference_params["num_iter"] == 10
    assert len(agent.qs_hist) == len(fixture["steps"])
    assert agent.q_pi_hist  # kept as pymdp keeps it


def test_policy_sep_prior_turns_use_bma_off_with_a_warning():
    fixture, A, B, C, D, E = load("tmaze_L2")
    with pytest.warns(UserWarning, match="use_BMA"):
        agent = ecaif.Agent(A=A, B=B, policy_sep_prior=True)
    assert agent.edge_handling_params == {"use_BMA": False, "policy_sep_prior": True}


def test_pD_gives_D_when_D_is_missing():
    fixture, A, B, C, D, E = load("random_1f_L2")
    counts = [3.0 * np.asarray(D[0]) + np.arange(len(D[0]))]
    agent = ecaif.Agent(A=A, B=B, pD=counts)
    np.testing.assert_allclose(agent.D[0], counts[0] / counts[0].sum())


def test_reset_keeps_the_action_so_the_next_prior_is_B_of_it_on_uniform_qs():
    fixture, A, B, C, D, E = load("random_1f_L2")
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, **agent_arguments(fixture))
    decisions(agent, fixture["steps"][:1])
    action = int(agent.action[0])
    agent.reset()
    assert agent.action is not None and agent.curr_timestep == 0
    obs = fixture["steps"][1]["obs"]
    qs = agent.infer_states(obs)
    # one factor: the posterior is softmax(ln(A[obs] + 1e-16) + ln(prior + 1e-16)) exactly
    n = agent.num_states[0]
    prior = B[0][:, :, action] @ np.full(n, 1.0 / n)
    log_posterior = np.log(A[0][obs[0], :] + 1e-16) + np.log(prior + 1e-16)
    expected = np.exp(log_posterior - log_posterior.max())
    np.testing.assert_allclose(qs[0], expected / expected.sum(), rtol=0, atol=1e-12)
    # and not the posterior of the prior D
    log_d = np.log(A[0][obs[0], :] + 1e-16) + np.log(D[0] + 1e-16)
    from_d = np.exp(log_d - log_d.max())
    assert np.abs(qs[0] - from_d / from_d.sum()).max() > 1e-3


def test_the_action_attribute_drives_the_next_prior():
    # pymdp reads self.action in infer_states, so a script may set it
    fixture, A, B, C, D, E = load("random_1f_L2")
    agent = ecaif.Agent(A=A, B=B, C=C, D=D)
    qs0 = agent.infer_states(fixture["steps"][0]["obs"])
    agent.action = np.array([2.0])
    prior = B[0][:, :, 2] @ qs0[0]
    obs = fixture["steps"][1]["obs"]
    log_posterior = np.log(A[0][obs[0], :] + 1e-16) + np.log(prior + 1e-16)
    expected = np.exp(log_posterior - log_posterior.max())
    np.testing.assert_allclose(agent.infer_states(obs)[0], expected / expected.sum(), rtol=0,
                               atol=1e-12)


def test_stochastic_selection_draws_from_numpys_global_rng():
    fixture, A, B, C, D, E = load("tmaze_L2")
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, policy_len=2, action_selection="stochastic",
                        alpha=2.0)
    obs = fixture["steps"][0]["obs"]
    agent.infer_states(obs)
    agent.infer_policies()
    marginals = [m / m.sum() for m in agent.action_marginals]
    for seed in range(20):
        np.random.seed(seed)
        action = agent.sample_action()
        # the same draws, made here from softmax(alpha ln(marginal + 1e-16))
        np.random.seed(seed)
        for f, m in enumerate(marginals):
            logits = 2.0 * np.log(m + 1e-16)
            p = np.exp(logits - logits.max())
            expected = np.flatnonzero(np.random.multinomial(1, p / p.sum()))[0]
            assert action[f] == expected, f"seed {seed} factor {f}"


def test_full_sampling_takes_the_first_step_of_the_best_policy():
    fixture, A, B, C, D, E = load("random_3f_L2")
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, sampling_mode="full", **{
        k: v for k, v in agent_arguments(fixture).items() if k != "sampling_mode"})
    for step in fixture["steps"]:
        agent.infer_states(step["obs"])
        q_pi, _ = agent.infer_policies()
        action = agent.sample_action()
        np.testing.assert_array_equal(action, agent.policies[int(np.argmax(q_pi))][0, :])
        assert action.dtype == np.float64


def test_above_max_policies_only_the_marginals_are_computed():
    fixture, A, B, C, D, E = load("world_baseline_ur5e_P12_L2")
    options = agent_arguments(fixture)
    full = ecaif.Agent(A=A, B=B, C=C, D=D, **options)
    small = ecaif.Agent(A=A, B=B, C=C, D=D, max_policies=100, **options)
    assert small.num_policies == 144
    for step in fixture["steps"]:
        full.infer_states(step["obs"])
        small.infer_states(step["obs"])
        q_pi, G = full.infer_policies()
        assert small.infer_policies() == (None, None)
        np.testing.assert_allclose(small.action_marginals[0], full.action_marginals[0],
                                   rtol=0, atol=1e-9)
        np.testing.assert_array_equal(small.sample_action(), full.sample_action())
    # the lists of one entry per policy are still built, as pymdp builds them
    assert len(small.policies) == 144 and small.E.shape == (144,)
    # what needs every policy's q_pi or G refuses, naming max_policies
    full_mode = ecaif.Agent(A=A, B=B, C=C, D=D, max_policies=100, sampling_mode="full",
                            policy_len=2)
    full_mode.infer_states(fixture["steps"][0]["obs"])
    full_mode.infer_policies()
    with pytest.raises(ValueError, match="max_policies"):
        full_mode.sample_action()
    with pytest.raises(ValueError, match="max_policies"):
        ecaif.Agent(A=A, B=B, max_policies=100, policy_len=2, E=np.linspace(1.0, 2.0, 144))


def test_the_layout_is_found_in_A_or_stated():
    fixture, A, B, C, D, E = load("world_baseline_ur5e_P12_L2")
    assert ecaif.Agent(A=A, B=B).components == [11, 12]
    assert ecaif.Agent(A=A, B=B, components=[11, 12]).components == [11, 12]
    fixture, A, B, C, D, E = load("tmaze_L2")
    assert ecaif.Agent(A=A, B=B).components is None


def test_preferences_changed_between_steps_take_effect_as_in_pymdp():
    # pymdp reads self.C at every infer_policies; so does ecaif.Agent
    fixture, A, B, C, D, E = load("tmaze_L2")
    options = agent_arguments(fixture)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, **options)
    obs = fixture["steps"][0]["obs"]
    agent.infer_states(obs)
    _, G_before = agent.infer_policies()
    stronger = [c.copy() for c in C]
    stronger[1] = 3.0 * stronger[1]  # reward and punishment three times as strong
    agent.C[1] = stronger[1]
    _, G_after = agent.infer_policies()
    reference = ecaif.Agent(A=A, B=B, C=stronger, D=D, **options)
    reference.infer_states(obs)
    _, G_reference = reference.infer_policies()
    np.testing.assert_array_equal(G_after, G_reference)
    assert np.abs(G_after - G_before).max() > 1e-3


def test_the_constructor_has_pymdps_parameters_in_pymdps_order():
    import inspect
    # pymdp 0.0.7.1's Agent.__init__ (pymdp/agent.py): names, order and defaults
    pymdp = [("A", inspect.Parameter.empty), ("B", inspect.Parameter.empty), ("C", None),
             ("D", None), ("E", None), ("pA", None), ("pB", None), ("pD", None),
             ("num_controls", None), ("policy_len", 1), ("inference_horizon", 1),
             ("control_fac_idx", None), ("policies", None), ("gamma", 16.0), ("alpha", 16.0),
             ("use_utility", True), ("use_states_info_gain", True),
             ("use_param_info_gain", False), ("action_selection", "deterministic"),
             ("sampling_mode", "marginal"), ("inference_algo", "VANILLA"),
             ("inference_params", None), ("modalities_to_learn", "all"), ("lr_pA", 1.0),
             ("factors_to_learn", "all"), ("lr_pB", 1.0), ("lr_pD", 1.0), ("use_BMA", True),
             ("policy_sep_prior", False), ("save_belief_hist", False)]
    parameters = list(inspect.signature(ecaif.Agent).parameters.values())
    assert [(p.name, p.default) for p in parameters[:len(pymdp)]] == pymdp
    # ecaif's own come after, keyword-only
    assert all(p.kind == inspect.Parameter.KEYWORD_ONLY for p in parameters[len(pymdp):])


def test_each_decisions_G_and_q_pi_are_arrays_of_their_own():
    # infer_policies hands the core's vectors to numpy without a copy: the arrays of one step
    # keep their values through later steps and after the agent is gone, and share nothing
    fixture, A, B, C, D, E = load("random_1f_L2")
    options = agent_arguments(fixture)
    agent = ecaif.Agent(A=A, B=B, C=C, D=D, E=E, **options)
    first, second = fixture["steps"][0], fixture["steps"][1]
    agent.infer_states(first["obs"])
    q_first, G_first = agent.infer_policies()
    kept = (q_first.copy(), G_first.copy())
    agent.sample_action()
    agent.infer_states(second["obs"])
    q_second, G_second = agent.infer_policies()
    G_second_kept = G_second.copy()
    assert not np.shares_memory(q_first, q_second) and not np.shares_memory(G_first, G_second)
    assert not np.shares_memory(q_second, G_second)
    del agent
    np.testing.assert_array_equal(q_first, kept[0])
    np.testing.assert_array_equal(G_first, kept[1])
    np.testing.assert_allclose(q_first.sum(), 1.0, rtol=0, atol=1e-12)
    G_first[0] += 1.0  # writable, and only its own
    assert G_first[0] == kept[1][0] + 1.0
    np.testing.assert_array_equal(G_second, G_second_kept)
    assert q_first.dtype == G_first.dtype == np.float64 and q_first.flags.c_contiguous
