"""ecaif.make: a scenario case of the cell as an environment with Gymnasium's conventions
(without depending on gymnasium): ``reset(seed=)`` -> (obs, info), ``step(action)`` ->
(obs, reward, terminated, truncated, info), ``action_names``, ``render()``, ``close()``.

Actions are the controls of the case's EC-AIF model (``action_names[u]``, e.g.
"Move(UR5e,P7)") and observations are that model's observations (one int per modality: the
value of each component, None when the world cannot see it), so an ``ecaif.Agent`` built on
``env.model("ecaif")`` drives the environment directly. The worlds are the project's
(scenarios/symbolic_world.h, scenarios/mujoco_world.h); the episode follows the case: its
events fire before the observation of their timestep (a set_target event rewrites the
preferences, ``env.preferences()``, which an agent built before it takes as ``agent.C``), the
reward is 1.0 on a step after which every targeted object rests on its target, which also
terminates the episode, and the episode is truncated after the case's T steps.
"""

import pathlib

import numpy as np

from . import _env

BACKENDS = ("symbolic", "mujoco") if _env.mujoco_built else ("symbolic",)


class Env:
    """A scenario case with its world; made by ``make``."""

    def __init__(self, scenario_file, case, backend, seed, overrides):
        if backend not in BACKENDS:
            raise ValueError(f"backend: expected one of {', '.join(map(repr, BACKENDS))}, "
                             f"found {backend!r}")
        self._env = _env.Environment(str(scenario_file), case, backend, list(overrides))
        self.backend = backend
        self.case = self._env.case_name
        self._seed = 0 if seed is None else int(seed)
        self._closed = False

    @property
    def action_names(self):
        """The name of every action (control of the EC-AIF model), in control order."""
        return self._env.action_names

    @property
    def num_actions(self):
        """The number of actions."""
        return len(self._env.action_names)

    def model(self, kind="ecaif", controller=0):
        """Returns the case's generative model as the builders make it, as pymdp takes it: a dict
        with A, B, C, D (lists of dense float64 arrays; the paper's EC-AIF B is 3375 x 3375 x 20,
        1.8 GB), components (the joint state's component sizes, first slowest) and
        control_names. `kind` is "ecaif" or "aif" (robot `controller`'s agent-centric model,
        whose controls are that robot's only). The preferences are those of the current
        targets."""
        return self._env.model(kind, int(controller))

    def preferences(self, kind="ecaif", controller=0):
        """Returns the log-preferences C of model `kind` ("ecaif" or "aif" for robot
        `controller`) for the current targets, one float64 array per modality: after a
        set_target event, ``agent.C = env.preferences()`` gives an agent the new target."""
        self._check_open()
        return self._env.preferences(kind, int(controller))

    def observe(self, kind="ecaif", controller=0):
        """Returns the observation of the world now in model `kind`'s terms: the EC-AIF model's
        (what reset and step return) or robot `controller`'s agent-centric model's ("aif"),
        one int per modality (None where missing). An agent-centric agent's action is sent by
        name: ``env.step(env.action_names.index(model["control_names"][u]))``."""
        self._check_open()
        if kind == "ecaif":
            return self._env.observation()
        if kind != "aif":
            raise ValueError(f"kind: expected 'ecaif' or 'aif', found {kind!r}")
        return self._env.baseline_observation(int(controller))

    def reset(self, seed=None, options=None):
        """Starts an episode (the seed of make, or `seed`); returns (obs, info)."""
        self._check_open()
        if seed is not None:
            self._seed = int(seed)
        obs = self._env.reset(self._seed)
        return obs, self._info(outcome=None, text="")

    def step(self, action):
        """Applies `action` (an action index, or an ecaif.Agent's action array of one entry);
        returns (obs, reward, terminated, truncated, info)."""
        self._check_open()
        control = int(np.asarray(action).ravel()[0]) if np.ndim(action) else int(action)
        outcome, text = self._env.step(control)
        success = self._env.is_success()
        obs = self._env.observation()
        truncated = not success and self._env.timestep >= self._env.horizon
        return obs, 1.0 if success else 0.0, success, truncated, self._info(outcome, text)

    def render(self):
        """Returns the last frame, an (H, W, 3) uint8 array, on MuJoCo (after reset or a step);
        None on the symbolic world, which draws nothing."""
        self._check_open()
        return self._env.render()

    def close(self):
        """Releases the world; the environment cannot be used afterwards."""
        self._env = None
        self._closed = True

    def _info(self, outcome, text):
        """The info dict: timestep, the world's hands and objects (grid labels), the targets,
        the events just fired and the outcome of the last action."""
        info = dict(self._env.world_state())
        info.update(timestep=self._env.timestep, targets=self._env.targets(),
                    events=list(self._env.fired), outcome=outcome, outcome_text=text,
                    sim_time=self._env.sim_time)
        return info

    def _check_open(self):
        """Raises ValueError once closed."""
        if self._closed:
            raise ValueError("the environment is closed")


def make(scenario_file, case=None, backend="symbolic", seed=0, overrides=()):
    """Returns the environment of case `case` (a name; None: the file's first case) of the
    scenario file `scenario_file` (scenarios/data/*.yaml) on `backend` ("symbolic" or
    "mujoco"), seeded with `seed`; `overrides` are the scenario's KEY=VALUE overrides (e.g.
    "agent.policy_len=2"). Raises ValueError for a bad file, case or backend."""
    return Env(pathlib.Path(scenario_file), "" if case is None else case, backend, seed,
               overrides)
