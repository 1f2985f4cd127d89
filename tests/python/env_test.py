"""ecaif.make on the symbolic world: Gymnasium's conventions, the builders' models as numpy
arrays, and an ecaif.Agent on the EC-AIF model solving the paper's S1b (the handover to P5) in
the four moves the paper reports. The MuJoCo backend is exercised only for its frame (one
reset), since its episodes take seconds of physics."""

import pathlib

import numpy as np
import pytest

import ecaif
from ecaif import _env

PAPER = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "data" / "paper.yaml"


def test_reset_and_step_follow_gymnasium_conventions():
    env = ecaif.make(PAPER, case="S1b", backend="symbolic", seed=3)
    obs, info = env.reset(seed=3)
    assert len(obs) == 3 and all(isinstance(o, int) for o in obs)
    assert info["timestep"] == 0 and info["targets"] == ["P5"]
    assert info["objects"]["object"] == "P7"
    stop = env.action_names.index("Stop(UR5e)")
    obs2, reward, terminated, truncated, info = env.step(stop)
    assert obs2 == obs and reward == 0.0 and not terminated and not truncated
    assert info["timestep"] == 1 and info["outcome"] == "nothing"
    assert env.render() is None  # the symbolic world draws nothing
    env.close()
    with pytest.raises(ValueError, match="closed"):
        env.reset()


def test_the_episode_is_truncated_after_the_cases_T_steps():
    env = ecaif.make(PAPER, case="S1b")
    env.reset()
    stop = env.action_names.index("Stop(COBOTTA)")
    truncated = False
    for t in range(10):  # S1b's T
        assert not truncated
        _, _, terminated, truncated, info = env.step(stop)
        assert not terminated
    assert truncated and info["timestep"] == 10


def test_the_models_are_the_builders_as_pymdp_takes_them():
    env = ecaif.make(PAPER, case="S1b")
    model = env.model("ecaif")
    assert [a.shape for a in model["A"]] == [(15, 3375)] * 3
    assert model["B"][0].shape == (3375, 3375, 20)
    np.testing.assert_allclose(model["B"][0].sum(axis=0), 1.0)
    assert model["components"] == [15, 15, 15]
    assert model["control_names"] == env.action_names
    baseline = env.model("aif", controller=0)
    assert baseline["B"][0].shape[2] == len(baseline["control_names"]) == 12
    with pytest.raises(ValueError, match="kind"):
        env.model("optimal")


def test_an_agent_on_the_ecaif_model_solves_s1b_by_a_handover():
    env = ecaif.make(PAPER, case="S1b", overrides=["agent.policy_len=4"])
    model = env.model("ecaif")
    agent = ecaif.Agent(A=model["A"], B=model["B"], C=model["C"], D=model["D"], policy_len=4)
    assert agent.components == [15, 15, 15]  # found in A, as the builder states it
    obs, info = env.reset()
    moves = []
    for _ in range(10):
        agent.infer_states(obs)
        agent.infer_policies()
        action = agent.sample_action()
        moves.append(env.action_names[int(action[0])])
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert terminated and reward == 1.0
    assert info["objects"]["object"] == "P5"
    # UR5e brings the object to the intermediate point, COBOTTA takes it on to P5
    assert len(moves) == 4
    assert moves[0].startswith("Move(UR5e") and moves[-1] == "Move(COBOTTA,P5)"


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match="backend"):
        ecaif.make(PAPER, case="S1b", backend="gazebo")
    with pytest.raises(ValueError):
        ecaif.make(PAPER, case="S9z")
    with pytest.raises(ValueError):
        ecaif.make(PAPER.with_name("missing.yaml"), case="S1b")
    env = ecaif.make(PAPER, case="S1b")
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(99)


@pytest.mark.skipif(not _env.mujoco_built, reason="the MuJoCo world is not built")
def test_mujoco_renders_the_cell_after_reset():
    env = ecaif.make(PAPER, case="S1b", backend="mujoco", seed=1)
    obs, info = env.reset()
    assert info["objects"]["object"] == "P7"
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 0  # not a blank image
    env.close()


def test_a_baseline_agent_drives_the_cell_through_its_own_model():
    env = ecaif.make(PAPER, case="S1a")
    model = env.model("aif", controller=0)  # UR5e's agent-centric model
    agent = ecaif.Agent(A=model["A"], B=model["B"], C=model["C"], D=model["D"], policy_len=2)
    env.reset()
    for _ in range(10):
        agent.infer_states(env.observe("aif", controller=0))
        agent.infer_policies()
        name = model["control_names"][int(agent.sample_action()[0])]
        _, reward, terminated, truncated, info = env.step(env.action_names.index(name))
        if terminated or truncated:
            break
    # S1a's target lies in UR5e's reach, so UR5e alone places the object there
    assert terminated and reward == 1.0
    with pytest.raises(ValueError, match="kind"):
        env.observe("optimal")


def test_a_set_target_event_reaches_an_agent_through_its_preferences():
    # S1c: target P12, changed to P5 after the first timestep
    env = ecaif.make(PAPER, case="S1c")
    model = env.model("ecaif")
    agent = ecaif.Agent(A=model["A"], B=model["B"], C=model["C"], D=model["D"], policy_len=4)
    obs, info = env.reset()
    assert info["targets"] == ["P12"]
    events = []
    for _ in range(10):
        agent.infer_states(obs)
        agent.infer_policies()
        obs, reward, terminated, truncated, info = env.step(agent.sample_action())
        if info["events"]:
            events += info["events"]
            agent.C = env.preferences()
        if terminated or truncated:
            break
    assert events == ["set_target object P5"] and info["targets"] == ["P5"]
    assert terminated and info["objects"]["object"] == "P5"
