"""ecaif.Agent: pymdp 0.0.7.1's ``pymdp.agent.Agent`` on ecaif's core.

The class keeps pymdp's constructor arguments (names, order and defaults), methods and
attributes, with their shapes and dtypes, so that a pymdp script that changes only its import
gives the same numbers (docs/python.md lists what is supported and what raises). The state
(``qs``, ``q_pi``, ``G``, ``action``) lives here, in Python, and every step calls one pure
function of the core through ``ecaif._ecaif``: the model is converted once, at construction.

pymdp's behaviour is kept where it surprises: the prior of a step after the first is
``B[f][:, :, action[f]] @ qs[f]`` of the last posterior and the last action, also after
``reset()``, which resets ``qs`` to uniform but keeps ``action``; ``inference_params`` is
ignored (VANILLA always runs 10 iterations with ``dF_tol`` 0.001, as pymdp's Agent does).

Parameter learning (``pA``, ``pB``, ``pD`` and ``update_A``, ``update_B``, ``update_D``) changes
the agent's own core model in place (core/learning.h); ``A``, ``B``, ``pA`` and ``pB`` are then
read back from it as dense arrays on first access. Sophisticated inference takes pymdp.legacy
1.0.2's arguments (``sophisticated``, ``si_*``, ``H``, ``ii_*``; core/sophisticated.h).
"""

import inspect
import warnings

import numpy as np

from . import _ecaif
from ._arguments import (ACTION_SELECTIONS, MODEL_FILE_ARGUMENTS, PLANNERS, POLICY_LIST_LIMIT,
                         SAMPLING_MODES, SOPHISTICATED_PLANNERS, arrays, check_choice,
                         check_inference_algo, check_policies, check_sophisticated,
                         checked_prune_mass,
                         checked_num_controls, control_factors, core_planner, initial_prior,
                         list_or_none, obj_array, observation_indices, optional_obj_array,
                         policy_prior, preferences, transitions, unsupported)
# DENSE_RETURN_LIMIT and POLICY_LIST_LIMIT stay readable as ecaif.agent's, as before the split
from ._learning import DENSE_RETURN_LIMIT, Learning  # noqa: F401

# pymdp's VANILLA defaults, which its Agent uses whatever inference_params says.
_VANILLA_PARAMS = {"num_iter": 10, "dF": 1.0, "dF_tol": 0.001}

# Up to this many policies (the default of the max_policies argument), infer_policies returns G
# and q_pi for every policy, as pymdp does, so that a pymdp script gets the same numbers; above
# it (where pymdp could not hold its policies either: 10 million policies of 8 steps are 640 MB)
# only the action marginals are computed, since the tree planner does not enumerate policies.
# Writing out every policy's G and q_pi costs more than the decision itself on a large model
# (the paper's at policy_len 4: 160,000 policies, about 7 ms against 0.3 ms): a smaller
# max_policies buys that time back.
DEFAULT_MAX_POLICIES = 10_000_000

# The settings __init__ stores as attributes, as pymdp stores them (Agent._set_settings), and
# the sophisticated-inference ones (Agent._set_sophisticated).
_SETTINGS = ("gamma", "alpha", "use_utility", "use_states_info_gain", "use_param_info_gain",
             "action_selection", "sampling_mode", "planner", "modalities_to_learn", "lr_pA",
             "factors_to_learn", "lr_pB", "lr_pD")
_SOPHISTICATED_SETTINGS = ("si_horizon", "si_policy_prune_threshold",
                           "si_state_prune_threshold", "si_prune_penalty", "si_window",
                           "si_reference", "prune_mass")


def _draw(probabilities):
    """Returns an index drawn from `probabilities` with numpy's global RNG, one multinomial
    trial, as pymdp's utils.sample draws it (so np.random.seed gives pymdp's draws)."""
    onehot = np.random.multinomial(1, probabilities)
    return int(np.flatnonzero(onehot)[0])


def _softmax(x):
    """Returns exp(x - max x), normalised."""
    e = np.exp(x - x.max())
    return e / e.sum()


class Agent(Learning):
    """An active-inference agent with pymdp 0.0.7.1's Agent interface, on ecaif's core.

    Arguments are pymdp's (see its documentation for their meaning). Supported: A, B, C, D, E,
    pA, pB, pD (Dirichlet concentrations shaped like A, B and D, positive exactly where they
    are, with A = norm(pA), B = norm(pB), D = norm(pD) within 1e-6; pD is also the source of D
    when D is None), num_controls (equal to B's), policy_len, control_fac_idx, policies (only
    the full construct_policies list), gamma, alpha, use_utility, use_states_info_gain,
    use_param_info_gain, action_selection ("deterministic", "stochastic"), sampling_mode
    ("marginal", "full"), inference_algo ("VANILLA" or None), modalities_to_learn,
    factors_to_learn ("all" or a list of indices; factors_to_learn selects B's and D's), lr_pA,
    lr_pB, lr_pD (rates >= 0); accepted and inert as in pymdp for VANILLA: inference_horizon,
    inference_params (ignored, as pymdp's Agent ignores it), use_BMA, policy_sep_prior,
    save_belief_hist (keeps qs_hist and q_pi_hist). Raises ValueError naming the argument for
    what the core does not support: inference_algo "MMP" or other, time-dependent C (2-D), a
    custom policies list, E with entries <= 0, concentrations that do not fit their array.

    pymdp.legacy 1.0.2's keyword arguments (keyword-only here): sophisticated (True: its
    sophisticated inference, policy_len 1), si_horizon, si_policy_prune_threshold,
    si_state_prune_threshold, si_prune_penalty, and inductive planning with H (a goal prior
    per factor, as D), ii_depth and ii_threshold (sophisticated planners only).

    ecaif's own keyword arguments: ``planner`` ("tree", the default, or "enumerate": the same
    numbers; "si_pymdp", as sophisticated=True; "si", the in-depth sophisticated search at the
    agent's gamma, which searches a policy when its q is within ``si_window`` of the best),
    ``si_window`` (16), ``si_reference`` (run the reference search of the sophisticated
    planners: the same numbers within 1e-9), ``prune_mass`` ("auto", the default, or a number
    in [0, 1): the planners' cut, each belief cut to its most probable states holding
    1 - prune_mass of its mass; "auto" is 0.001 for "si", whose search would otherwise score
    every belief a noisy A keeps apart, and 0, exact, for the others; "si_pymdp" cuts nothing,
    as pymdp), ``components`` (the joint state's component sizes,
    core/component_layout.h; None finds them in A, docs/python.md) and ``max_policies`` (G and
    q_pi are returned up to this many policies, DEFAULT_MAX_POLICIES = 10 million; above it
    infer_policies returns (None, None) and only marginal sampling works; pass a larger one to
    get them, as pymdp would).
    """

    def __init__(self, A, B, C=None, D=None, E=None, pA=None, pB=None, pD=None,
                 num_controls=None, policy_len=1, inference_horizon=1, control_fac_idx=None,
                 policies=None, gamma=16.0, alpha=16.0, use_utility=True,
                 use_states_info_gain=True, use_param_info_gain=False,
                 action_selection="deterministic", sampling_mode="marginal",
                 inference_algo="VANILLA", inference_params=None, modalities_to_learn="all",
                 lr_pA=1.0, factors_to_learn="all", lr_pB=1.0, lr_pD=1.0, use_BMA=True,
                 policy_sep_prior=False, save_belief_hist=False, *, H=None, sophisticated=False,
                 si_horizon=3, si_policy_prune_threshold=1 / 16, si_state_prune_threshold=1 / 16,
                 si_prune_penalty=512, ii_depth=10, ii_threshold=1 / 16, planner="tree",
                 si_window=16.0, si_reference=False, prune_mass="auto", components=None,
                 max_policies=DEFAULT_MAX_POLICIES):
        # what the core does not do
        check_inference_algo(inference_algo)
        check_choice("action_selection", action_selection, ACTION_SELECTIONS)
        check_choice("sampling_mode", sampling_mode, SAMPLING_MODES)
        check_choice("planner", planner, PLANNERS)
        self._core_planner = core_planner(planner, sophisticated, policy_len, policies)

        # the model, as pymdp's attributes
        A = obj_array(arrays(A, "A"))
        B = transitions(B)
        self._set_sizes([int(a.shape[0]) for a in A], [int(b.shape[0]) for b in B],
                        checked_num_controls(num_controls, [int(b.shape[2]) for b in B]),
                        control_fac_idx)
        self.C = preferences(C, self.num_obs)
        pA = optional_obj_array(pA, "pA")
        pB = optional_obj_array(pB, "pB")
        self.pD = optional_obj_array(pD, "pD")
        self.D = initial_prior(D, self.pD, self.num_states)

        # the policies: pymdp's construct_policies order, of the given list's horizon if any
        self.policy_len = policy_len
        horizon, max_policies = int(policy_len), int(max_policies)
        if policies is not None:
            horizon = check_policies(policies, self.num_controls)
            policies = list(policies)
        self._set_policies(horizon, max_policies, policies)
        self._E, E_core = policy_prior(E, self.num_policies, self._max_policies)

        self._model = _ecaif.Model(list(A), list(B), list(self.C), list(self.D), E_core,
                                   components, pA=list_or_none(pA), pB=list_or_none(pB),
                                   pD=list_or_none(self.pD))
        self._C_used = [np.array(c) for c in self.C]
        # the dense A, B, pA, pB as given, until learning changes them
        self._dense = {"A": A, "B": B, "pA": pA, "pB": pB}

        # sophisticated inference and inductive planning (pymdp.legacy's H, I)
        self._set_sophisticated(si_horizon, si_policy_prune_threshold, si_state_prune_threshold,
                                si_prune_penalty, si_window, si_reference, prune_mass)
        self._set_inductive(H, ii_threshold, ii_depth)

        # the other settings, stored as pymdp stores them
        self._set_settings(gamma=gamma, alpha=alpha, use_utility=use_utility,
                           use_states_info_gain=use_states_info_gain,
                           use_param_info_gain=use_param_info_gain,
                           action_selection=action_selection, sampling_mode=sampling_mode,
                           planner=planner, modalities_to_learn=modalities_to_learn,
                           lr_pA=lr_pA, factors_to_learn=factors_to_learn, lr_pB=lr_pB,
                           lr_pD=lr_pD)
        self.edge_handling_params = {"use_BMA": use_BMA, "policy_sep_prior": policy_sep_prior}
        if policy_sep_prior and use_BMA:
            warnings.warn("policy_sep_prior=True turns use_BMA off (both are inert for "
                          "VANILLA inference)")
            self.edge_handling_params["use_BMA"] = False
        # pymdp sets the horizon to 1 when inference_algo is None, else keeps it
        self._start(1 if inference_algo is None else inference_horizon, save_belief_hist)

    @classmethod
    def from_model_file(cls, path, **overrides):
        """Returns an Agent on the model of a model file (docs/model-files.md) with the file's
        agent options, `overrides` (Agent arguments) taking precedence, and the file's steps
        (a list of dicts: obs and the reference results the file holds). The model is read
        sparse (the model file's reader, with its layout stated or found), so a model whose
        dense B would take gigabytes costs what its nonzeros cost; A and B are then None."""
        model, arguments, steps = _ecaif.load_model_file(str(path))
        arguments.update(overrides)
        agent = cls.__new__(cls)
        agent._init_from_model(model, arguments)
        return agent, steps

    def _init_from_model(self, model, arguments):
        """Sets the attributes of __init__ for an already built core model, from `arguments`
        (MODEL_FILE_ARGUMENTS; the others take __init__'s defaults)."""
        unknown = set(arguments) - MODEL_FILE_ARGUMENTS
        if unknown:
            raise ValueError(f"from_model_file: unsupported arguments {sorted(unknown)}")
        given = {**_INIT_DEFAULTS, **arguments}
        check_choice("action_selection", given["action_selection"], ACTION_SELECTIONS)
        check_choice("planner", given["planner"], PLANNERS)
        self.policy_len = int(given["policy_len"])
        self._core_planner = core_planner(given["planner"], given["sophisticated"],
                                          self.policy_len, None)
        self._model = model
        # A, B, pA and pB are read from the core (dense) on first access
        self._dense = {}
        self._set_sizes(list(model.num_obs), list(model.num_states), list(model.num_controls),
                        None)
        self._set_policies(self.policy_len, int(given["max_policies"]), None)
        self._E = None
        self._set_settings(**{name: given[name] for name in _SETTINGS})
        self._set_sophisticated(*(given[name] for name in _SOPHISTICATED_SETTINGS))
        self.H = None
        self.I = None if given.get("I") is None else obj_array(given["I"])
        self.pD = None if model.pD is None else obj_array(model.pD)
        self.edge_handling_params = {"use_BMA": True, "policy_sep_prior": False}
        self._start(1, False)
        # D from the model file, as the first prior, and C, as the preferences
        self.D = obj_array(model.D)
        self.C = obj_array(model.C)
        self._C_used = [np.array(c) for c in self.C]

    # --- the parts of construction ---

    def _set_sizes(self, num_obs, num_states, num_controls, control_fac_idx):
        """Stores the model's sizes as pymdp's attributes (lists of ints) and the controllable
        factors (control_fac_idx, None: every factor with more than one control; checked)."""
        self.num_obs = num_obs
        self.num_modalities = len(num_obs)
        self.num_states = num_states
        self.num_factors = len(num_states)
        self.num_controls = num_controls
        self.control_fac_idx = control_factors(control_fac_idx, num_controls)

    def _set_policies(self, horizon, max_policies, policies):
        """Stores the planning horizon (steps), the max_policies bound, the given policy list
        (None: built on first use) and the number of policies of that horizon."""
        self._horizon = horizon
        self._max_policies = max_policies
        self._policies = policies
        self.num_policies = _ecaif.num_policies(self.num_controls, self._horizon)

    def _set_settings(self, **settings):
        """Stores every setting of _SETTINGS (each a keyword of `settings`) as an attribute,
        as pymdp stores them, and checks the learning selections and rates (ValueError)."""
        for name in _SETTINGS:
            setattr(self, name, settings[name])
        self._learning_indices()

    def _set_sophisticated(self, si_horizon, si_policy_prune_threshold,
                           si_state_prune_threshold, si_prune_penalty, si_window, si_reference,
                           prune_mass):
        """Stores the sophisticated-inference settings, as pymdp.legacy's attributes, and the
        planners' cut prune_mass, checked: raises ValueError naming a horizon < 1, a threshold
        outside [0, 1], a negative penalty, a window < 1 or a prune_mass that is neither "auto"
        nor in [0, 1)."""
        check_sophisticated(si_horizon, si_policy_prune_threshold, si_state_prune_threshold,
                            si_prune_penalty, si_window)
        self.prune_mass = checked_prune_mass(prune_mass)
        self.sophisticated = self._core_planner in SOPHISTICATED_PLANNERS
        self.si_horizon = si_horizon
        self.si_policy_prune_threshold = si_policy_prune_threshold
        self.si_state_prune_threshold = si_state_prune_threshold
        self.si_prune_penalty = si_prune_penalty
        self.si_window = si_window
        self.si_reference = bool(si_reference)

    def _set_inductive(self, H, ii_threshold, ii_depth):
        """Stores the goal prior H (None: no inductive planning) and the inductive prior I the
        core computes from it; raises ValueError naming H with a classic planner."""
        self.H = None if H is None else obj_array(arrays(H, "H"))
        self.I = None
        if self.H is not None:
            if self._core_planner not in SOPHISTICATED_PLANNERS:
                raise unsupported("H", "inductive planning with the classic planners; it "
                                  "needs sophisticated=True or planner='si'")
            self.I = obj_array(_ecaif.backwards_induction(self._model, list(self.H),
                                                          float(ii_threshold), int(ii_depth)))

    def _start(self, inference_horizon, save_belief_hist):
        """Sets the inference attributes (VANILLA, pymdp's parameters, `inference_horizon`),
        the belief histories when `save_belief_hist`, and the state before the first step:
        no q_pi, G or action, qs uniform at time 0."""
        self.inference_algo = "VANILLA"
        self.inference_params = dict(_VANILLA_PARAMS)
        self.inference_horizon = inference_horizon
        if save_belief_hist:
            self.qs_hist = []
            self.q_pi_hist = []
        self.prev_obs = []
        self.q_pi = None
        self.G = None
        self.action_marginals = None
        self.reset()
        self.action = None
        self.prev_actions = None

    # --- attributes built on demand (pymdp builds them eagerly) ---

    @property
    def policies(self):
        """Every policy, a (policy_len, num_factors) int64 array each, in construct_policies
        order; built on first use. Raises ValueError above POLICY_LIST_LIMIT."""
        if self._policies is None:
            if self.num_policies > POLICY_LIST_LIMIT:
                raise ValueError(f"policies: {self.num_policies} policies exceed "
                                 f"{POLICY_LIST_LIMIT}, too many to list")
            self._policies = _ecaif.construct_policies(self.num_controls, self._horizon,
                                                       POLICY_LIST_LIMIT)
        return self._policies

    @property
    def E(self):
        """The prior over policies: the given E, else uniform (built on first use; raises
        ValueError above POLICY_LIST_LIMIT)."""
        if self._E is None:
            if self.num_policies > POLICY_LIST_LIMIT:
                raise ValueError(f"E: {self.num_policies} policies exceed {POLICY_LIST_LIMIT}, "
                                 f"too many to list")
            self._E = np.full(self.num_policies, 1.0 / self.num_policies)
        return self._E

    @property
    def components(self):
        """The component sizes of the joint state the core plans with (stated or found in A,
        first slowest), or None when A has no such structure."""
        return self._model.components

    # --- pymdp's methods ---

    def reset(self, init_qs=None):
        """Sets qs to uniform (or to `init_qs`) and the time to 0; keeps `action`, so the next
        prior is B under the last action applied to that qs (pymdp's behaviour). Returns qs."""
        self.curr_timestep = 0
        if init_qs is None:
            self.qs = obj_array([np.full(n, 1.0 / n) for n in self.num_states])
        else:
            self.qs = init_qs
        return self.qs

    def step_time(self):
        """Records the last action and advances the time by one step; returns the time."""
        if self.prev_actions is None:
            self.prev_actions = [self.action]
        else:
            self.prev_actions.append(self.action)
        self.curr_timestep += 1
        return self.curr_timestep

    def infer_states(self, observation, distr_obs=False):
        """Returns the posterior over states (an object array of one float64 vector per
        factor) given `observation`, one int per modality (None: not observed), under the
        prior D at the first step, else B under the last action applied to the last qs."""
        if distr_obs:
            raise unsupported("distr_obs", "distributional observations")
        obs = observation_indices(observation, self.num_modalities)
        if self.action is not None:
            prior = _ecaif.predict_states(self._model, list(self.qs),
                                          [int(a) for a in np.asarray(self.action).ravel()])
        else:
            prior = list(self.D)
        qs = obj_array(_ecaif.infer_states(self._model, obs, prior,
                                            _VANILLA_PARAMS["num_iter"],
                                            _VANILLA_PARAMS["dF_tol"]))
        if hasattr(self, "qs_hist"):
            self.qs_hist.append(qs)
        self.qs = qs
        return qs

    def planner_prune_mass(self):
        """Returns the cut the planner takes (core::PlannerOptions::prune_mass): prune_mass as
        given, or for "auto" 0.001 with the planner "si" (its nodes' beliefs lose the noise's
        tails, docs/method.md) and 0, exact, with the others."""
        if self.prune_mass == "auto":
            return _ecaif.auto_prune_mass(self._core_planner)
        return float(self.prune_mass)

    def infer_policies(self):
        """Returns (q_pi, G): the posterior over policies and each policy's (negative) expected
        free energy, 1-D float64 arrays in policy order, or (None, None) above max_policies.
        Also sets q_pi, G and action_marginals (one vector per factor). Uses the C the
        attribute holds now, as pymdp does (a script may change its preferences)."""
        self._sync_preferences()
        result = _ecaif.infer_policies(
            self._model, list(self.qs), self._horizon, float(self.gamma),
            bool(self.use_utility), bool(self.use_states_info_gain), self._core_planner,
            self._max_policies, use_param_info_gain=bool(self.use_param_info_gain),
            si_horizon=int(self.si_horizon),
            si_policy_prune_threshold=float(self.si_policy_prune_threshold),
            si_state_prune_threshold=float(self.si_state_prune_threshold),
            si_prune_penalty=float(self.si_prune_penalty), si_window=float(self.si_window),
            si_reference=bool(self.si_reference),
            inductive=[] if self.I is None else list(self.I),
            prune_mass=self.planner_prune_mass())
        if result["materialized"]:
            q_pi, G = result["q_pi"], result["G"]
        else:
            q_pi, G = None, None
        self.action_marginals = obj_array(result["action_marginals"])
        if hasattr(self, "q_pi_hist"):
            self.q_pi_hist.append(q_pi)
            if len(self.q_pi_hist) > self.inference_horizon:
                self.q_pi_hist = self.q_pi_hist[-(self.inference_horizon - 1):]
        self.q_pi = q_pi
        self.G = G
        return q_pi, G

    def sample_action(self):
        """Returns the action, a float64 array of one control per factor, selected from the
        action marginals (sampling_mode "marginal") or from q_pi ("full"): the argmax (first
        index on ties) or a draw from numpy's global RNG at precision alpha. Sets `action` and
        advances the time."""
        check_choice("action_selection", self.action_selection, ACTION_SELECTIONS)
        if self.action_marginals is None:
            raise ValueError("sample_action: call infer_policies first")
        if self.sampling_mode == "full":
            action = self._sample_policy()
        else:
            action = self._sample_marginals()
        self.action = action
        self.step_time()
        return action

    # --- helpers ---

    def _sync_preferences(self):
        """Gives the core model the C of the attribute when it changed since the last call."""
        current = arrays(self.C, "C")
        if len(current) == len(self._C_used) and all(
                c.shape == u.shape and np.array_equal(c, u)
                for c, u in zip(current, self._C_used)):
            return
        self._model = self._model.with_preferences(current)
        self._C_used = [np.array(c) for c in current]

    def _sample_marginals(self):
        """One control per factor from the normalised action marginals."""
        marginals = [m / m.sum() for m in self.action_marginals]
        action = np.zeros(self.num_factors)
        if self.action_selection == "deterministic":
            for f, m in enumerate(marginals):
                action[f] = np.argmax(m)
        else:
            probabilities = _ecaif.action_probabilities(marginals, float(self.alpha))
            for f, p in enumerate(probabilities):
                action[f] = _draw(p)
        return action

    def _sample_policy(self):
        """The first step of one policy, the argmax of q_pi or a draw at precision alpha."""
        if self.q_pi is None:
            raise ValueError(f"sampling_mode: 'full' needs q_pi of every policy, and "
                             f"{self.num_policies} policies exceed max_policies "
                             f"({self._max_policies})")
        if self.action_selection == "deterministic":
            index = int(np.argmax(self.q_pi))
        else:
            index = _draw(_softmax(np.log(self.q_pi + 1e-16) * self.alpha))
        return np.asarray(self.policies[index][0, :], dtype=np.float64)


# __init__'s defaults, which a model file's agent takes for the arguments it does not set.
_INIT_DEFAULTS = {name: parameter.default
                  for name, parameter in inspect.signature(Agent.__init__).parameters.items()
                  if parameter.default is not inspect.Parameter.empty}
