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
"""

import warnings

import numpy as np

from . import _ecaif

# pymdp's VANILLA defaults, which its Agent uses whatever inference_params says.
_VANILLA_PARAMS = {"num_iter": 10, "dF": 1.0, "dF_tol": 0.001}

# Up to this many policies (the default of the max_policies argument), infer_policies returns G
# and q_pi for every policy; above it only the action marginals are computed (the tree planner
# does not enumerate policies), as `ecaif infer` prints G and q_pi only up to 100,000. Writing
# out 160,000 policies' G and q_pi (the paper's model at policy_len 4) costs more than the
# decision: about 7 ms against 0.3 ms.
DEFAULT_MAX_POLICIES = 100_000

# The ``policies`` and ``E`` attributes, lists of one entry per policy, are built (on first use)
# up to this many policies: the core's own bound on enumerating policies.
POLICY_LIST_LIMIT = 10_000_000


def _obj_array(arrays):
    """Returns a 1-D numpy object array holding `arrays` (pymdp's utils.obj_array layout)."""
    out = np.empty(len(arrays), dtype=object)
    for i, a in enumerate(arrays):
        out[i] = a
    return out


def _arrays(value, name):
    """Returns the per-modality (or per-factor) float64 arrays of `value`.

    `value` is a numpy object array (pymdp's utils.obj_array), a list or tuple of arrays, or a
    single numeric ndarray, which stands for one modality or factor (as pymdp accepts it).
    Raises ValueError naming `name` when an entry is not numeric.
    """
    if isinstance(value, np.ndarray) and value.dtype != object:
        entries = [value]
    elif isinstance(value, (np.ndarray, list, tuple)):
        entries = list(value)
    else:
        raise ValueError(f"{name}: expected a numpy object array, a list of arrays or an "
                         f"ndarray, found {type(value).__name__}")
    out = []
    for i, entry in enumerate(entries):
        try:
            out.append(np.ascontiguousarray(entry, dtype=np.float64))
        except (TypeError, ValueError) as error:
            raise ValueError(f"{name}[{i}]: expected a numeric array ({error})") from None
    return out


def _unsupported(name, why):
    """Returns the ValueError for an argument the core does not support."""
    return ValueError(f"{name}: {why} (not supported by ecaif.Agent; see docs/python.md)")


def _draw(probabilities):
    """Returns an index drawn from `probabilities` with numpy's global RNG, one multinomial
    trial, as pymdp's utils.sample draws it (so np.random.seed gives pymdp's draws)."""
    onehot = np.random.multinomial(1, probabilities)
    return int(np.flatnonzero(onehot)[0])


def _softmax(x):
    """Returns exp(x - max x), normalised."""
    e = np.exp(x - x.max())
    return e / e.sum()


class Agent:
    """An active-inference agent with pymdp 0.0.7.1's Agent interface, on ecaif's core.

    Arguments are pymdp's (see its documentation for their meaning). Supported: A, B, C, D, E,
    pD (the source of D when D is None), num_controls (equal to B's), policy_len, control_fac_idx,
    policies (only the full construct_policies list), gamma, alpha, use_utility,
    use_states_info_gain, action_selection ("deterministic", "stochastic"), sampling_mode
    ("marginal", "full"), inference_algo ("VANILLA" or None); accepted and inert as in pymdp for
    VANILLA: inference_horizon, inference_params (ignored, as pymdp's Agent ignores it),
    modalities_to_learn, lr_pA, factors_to_learn, lr_pB, lr_pD, use_BMA, policy_sep_prior,
    save_belief_hist (keeps qs_hist and q_pi_hist). Raises ValueError naming the argument for
    what the core does not support: pA, pB (parameter learning), use_param_info_gain=True,
    inference_algo "MMP" or other, time-dependent C (2-D), a custom policies list, E with
    entries <= 0, sophisticated=True.

    ecaif's own keyword arguments: ``planner`` ("tree", the default, or "enumerate": the same
    numbers), ``components`` (the joint state's component sizes, core/component_layout.h; None
    finds them in A, docs/python.md) and ``max_policies`` (G and q_pi are returned up to this
    many policies, DEFAULT_MAX_POLICIES = 100,000; above it infer_policies returns (None, None)
    and only marginal sampling works; pass a larger one to get them, as pymdp would).
    """

    def __init__(
        self,
        A,
        B,
        C=None,
        D=None,
        E=None,
        pA=None,
        pB=None,
        pD=None,
        num_controls=None,
        policy_len=1,
        inference_horizon=1,
        control_fac_idx=None,
        policies=None,
        gamma=16.0,
        alpha=16.0,
        use_utility=True,
        use_states_info_gain=True,
        use_param_info_gain=False,
        action_selection="deterministic",
        sampling_mode="marginal",
        inference_algo="VANILLA",
        inference_params=None,
        modalities_to_learn="all",
        lr_pA=1.0,
        factors_to_learn="all",
        lr_pB=1.0,
        lr_pD=1.0,
        use_BMA=True,
        policy_sep_prior=False,
        save_belief_hist=False,
        *,
        sophisticated=False,
        planner="tree",
        components=None,
        max_policies=DEFAULT_MAX_POLICIES,
    ):
        # what the core does not do
        if pA is not None:
            raise _unsupported("pA", "parameter learning of A (pA, lr_pA, update_A)")
        if pB is not None:
            raise _unsupported("pB", "parameter learning of B (pB, lr_pB, update_B)")
        if use_param_info_gain:
            raise _unsupported("use_param_info_gain", "the parameter information gain term")
        if sophisticated:
            raise _unsupported("sophisticated", "sophisticated inference")
        if inference_algo not in (None, "VANILLA"):
            raise _unsupported("inference_algo", f"{inference_algo!r}; only 'VANILLA' is")
        _check_choice("action_selection", action_selection, ("deterministic", "stochastic"))
        _check_choice("sampling_mode", sampling_mode, ("marginal", "full"))
        _check_choice("planner", planner, ("tree", "enumerate"))

        # the model, as pymdp's attributes
        self.A = _obj_array(_arrays(A, "A"))
        self.B = _obj_array(_arrays(B, "B"))
        for f, b in enumerate(self.B):
            if b.ndim != 3:
                raise ValueError(f"B[{f}]: expected [num_states, num_states, num_controls], "
                                 f"found shape {b.shape}")
        self.num_obs = [int(a.shape[0]) for a in self.A]
        self.num_modalities = len(self.num_obs)
        self.num_states = [int(b.shape[0]) for b in self.B]
        self.num_factors = len(self.num_states)
        b_controls = [int(b.shape[2]) for b in self.B]
        if num_controls is not None and list(num_controls) != b_controls:
            raise _unsupported("num_controls", f"{list(num_controls)} differs from B's "
                               f"{b_controls}")
        self.num_controls = b_controls
        if control_fac_idx is None:
            control_fac_idx = [f for f, n in enumerate(self.num_controls) if n > 1]
        else:
            control_fac_idx = [int(f) for f in control_fac_idx]
            for f in control_fac_idx:
                if not 0 <= f < self.num_factors or self.num_controls[f] < 2:
                    raise ValueError(f"control_fac_idx: factor {f} is not a factor with more "
                                     f"than one control (num_controls {self.num_controls})")
        self.control_fac_idx = control_fac_idx

        if C is None:
            self.C = _obj_array([np.zeros(n) for n in self.num_obs])
        else:
            self.C = _obj_array(_arrays(C, "C"))
            for m, c in enumerate(self.C):
                if c.ndim != 1:
                    raise _unsupported(f"C[{m}]", f"time-dependent preferences (shape "
                                       f"{c.shape}); give one vector per modality")
        if D is not None:
            self.D = _obj_array(_arrays(D, "D"))
        elif pD is not None:
            self.D = _obj_array([d / d.sum(axis=0) for d in _arrays(pD, "pD")])
        else:
            self.D = _obj_array([np.full(n, 1.0 / n) for n in self.num_states])
        self.pA, self.pB, self.pD = pA, pB, pD

        # the policies: pymdp's construct_policies order, of the given list's horizon if any
        self.policy_len = policy_len
        self._horizon = int(policy_len)
        self._max_policies = int(max_policies)
        self._policies = None
        if policies is not None:
            self._horizon = _check_policies(policies, self.num_controls)
            self._policies = list(policies)
        self.num_policies = _ecaif.num_policies(self.num_controls, self._horizon)

        self._E = None
        E_core = None
        if E is not None:
            self._E = np.asarray(E, dtype=np.float64)
            if self._E.ndim != 1 or self._E.size != self.num_policies:
                raise ValueError(f"E: expected one entry per policy ({self.num_policies}), "
                                 f"found shape {self._E.shape}")
            if np.any(self._E <= 0):
                raise _unsupported("E", "a prior with entries <= 0")
            if np.any(self._E != self._E[0]):
                E_core = self._E  # a uniform E changes nothing
                if self.num_policies > self._max_policies:
                    raise ValueError(f"E: a non-uniform prior needs G of every policy, and "
                                     f"{self.num_policies} policies exceed max_policies "
                                     f"({self._max_policies})")

        self._model = _ecaif.Model(list(self.A), list(self.B), list(self.C), list(self.D),
                                   E_core, components)
        self._C_used = [np.array(c) for c in self.C]

        # the other settings, stored as pymdp stores them
        self.gamma = gamma
        self.alpha = alpha
        self.use_utility = use_utility
        self.use_states_info_gain = use_states_info_gain
        self.use_param_info_gain = use_param_info_gain
        self.action_selection = action_selection
        self.sampling_mode = sampling_mode
        self.planner = planner
        self.modalities_to_learn = modalities_to_learn
        self.lr_pA = lr_pA
        self.factors_to_learn = factors_to_learn
        self.lr_pB = lr_pB
        self.lr_pD = lr_pD
        self.edge_handling_params = {"use_BMA": use_BMA, "policy_sep_prior": policy_sep_prior}
        if policy_sep_prior and use_BMA:
            warnings.warn("policy_sep_prior=True turns use_BMA off (both are inert for "
                          "VANILLA inference)")
            self.edge_handling_params["use_BMA"] = False
        self.inference_algo = "VANILLA"
        self.inference_params = dict(_VANILLA_PARAMS)
        # pymdp sets the horizon to 1 when inference_algo is None, else keeps it
        self.inference_horizon = 1 if inference_algo is None else inference_horizon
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
            self.qs = _obj_array([np.full(n, 1.0 / n) for n in self.num_states])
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
            raise _unsupported("distr_obs", "distributional observations")
        obs = _observation(observation, self.num_modalities)
        if self.action is not None:
            prior = _ecaif.predict_states(self._model, list(self.qs),
                                          [int(a) for a in np.asarray(self.action).ravel()])
        else:
            prior = list(self.D)
        qs = _obj_array(_ecaif.infer_states(self._model, obs, prior,
                                            _VANILLA_PARAMS["num_iter"],
                                            _VANILLA_PARAMS["dF_tol"]))
        if hasattr(self, "qs_hist"):
            self.qs_hist.append(qs)
        self.qs = qs
        return qs

    def infer_policies(self):
        """Returns (q_pi, G): the posterior over policies and each policy's (negative) expected
        free energy, 1-D float64 arrays in policy order, or (None, None) above max_policies.
        Also sets q_pi, G and action_marginals (one vector per factor). Uses the C the
        attribute holds now, as pymdp does (a script may change its preferences)."""
        self._sync_preferences()
        result = _ecaif.infer_policies(self._model, list(self.qs), self._horizon,
                                       float(self.gamma), bool(self.use_utility),
                                       bool(self.use_states_info_gain), self.planner,
                                       self._max_policies)
        if result["materialized"]:
            q_pi, G = result["q_pi"], result["G"]
        else:
            q_pi, G = None, None
        self.action_marginals = _obj_array(result["action_marginals"])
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
        _check_choice("action_selection", self.action_selection, ("deterministic", "stochastic"))
        if self.action_marginals is None:
            raise ValueError("sample_action: call infer_policies first")
        if self.sampling_mode == "full":
            action = self._sample_policy()
        else:
            action = self._sample_marginals()
        self.action = action
        self.step_time()
        return action

    def update_A(self, obs):
        """Not supported: parameter learning."""
        raise NotImplementedError("update_A: parameter learning is not supported by ecaif.Agent")

    def update_B(self, qs_prev):
        """Not supported: parameter learning."""
        raise NotImplementedError("update_B: parameter learning is not supported by ecaif.Agent")

    def update_D(self, qs_t0=None):
        """Not supported: parameter learning."""
        raise NotImplementedError("update_D: parameter learning is not supported by ecaif.Agent")

    # --- helpers ---

    def _sync_preferences(self):
        """Gives the core model the C of the attribute when it changed since the last call."""
        current = _arrays(self.C, "C")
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
        """Sets the attributes of __init__ for an already built core model."""
        unknown = set(arguments) - {"policy_len", "gamma", "alpha", "use_utility",
                                    "use_states_info_gain", "action_selection",
                                    "sampling_mode", "planner", "max_policies"}
        if unknown:
            raise ValueError(f"from_model_file: unsupported arguments {sorted(unknown)}")
        _check_choice("action_selection", arguments.get("action_selection", "deterministic"),
                      ("deterministic", "stochastic"))
        self._model = model
        self.A = self.B = None
        self.num_obs = list(model.num_obs)
        self.num_modalities = len(self.num_obs)
        self.num_states = list(model.num_states)
        self.num_factors = len(self.num_states)
        self.num_controls = list(model.num_controls)
        self.control_fac_idx = [f for f, n in enumerate(self.num_controls) if n > 1]
        self.policy_len = int(arguments.get("policy_len", 1))
        self._horizon = self.policy_len
        self._max_policies = int(arguments.get("max_policies", DEFAULT_MAX_POLICIES))
        self._policies = None
        self._E = None
        self.num_policies = _ecaif.num_policies(self.num_controls, self._horizon)
        self.gamma = arguments.get("gamma", 16.0)
        self.alpha = arguments.get("alpha", 16.0)
        self.use_utility = arguments.get("use_utility", True)
        self.use_states_info_gain = arguments.get("use_states_info_gain", True)
        self.use_param_info_gain = False
        self.action_selection = arguments.get("action_selection", "deterministic")
        self.sampling_mode = arguments.get("sampling_mode", "marginal")
        self.planner = arguments.get("planner", "tree")
        self.pA = self.pB = self.pD = None
        self.edge_handling_params = {"use_BMA": True, "policy_sep_prior": False}
        self.inference_algo = "VANILLA"
        self.inference_params = dict(_VANILLA_PARAMS)
        self.inference_horizon = 1
        self.prev_obs = []
        self.q_pi = None
        self.G = None
        self.action_marginals = None
        self.reset()
        self.action = None
        self.prev_actions = None
        # D from the model file, as the first prior, and C, as the preferences
        self.D = _obj_array(model.D)
        self.C = _obj_array(model.C)
        self._C_used = [np.array(c) for c in self.C]


def _check_choice(name, value, choices):
    """Raises ValueError naming `name` unless `value` is one of `choices`."""
    if value not in choices:
        raise _unsupported(name, f"{value!r}; expected one of {', '.join(map(repr, choices))}")


def _observation(observation, num_modalities):
    """Returns `observation` as a list of one int (or None) per modality; a single int stands
    for a one-modality observation."""
    if isinstance(observation, (int, np.integer)):
        observation = [observation]
    obs = []
    for m, o in enumerate(tuple(observation)):
        if o is None:
            obs.append(None)
        elif isinstance(o, (int, np.integer)) or (isinstance(o, float) and o.is_integer()):
            obs.append(int(o))
        else:
            raise ValueError(f"observation[{m}]: expected an int index, found {o!r}")
    if len(obs) != num_modalities:
        raise ValueError(f"observation: expected {num_modalities} entries (one per modality), "
                         f"found {len(obs)}")
    return obs


def _check_policies(policies, num_controls):
    """Returns the horizon of `policies` when they are every policy of that horizon in
    construct_policies order; raises ValueError naming `policies` otherwise."""
    policies = list(policies)
    if not policies:
        raise ValueError("policies: expected at least one policy")
    first = np.asarray(policies[0])
    if first.ndim != 2 or first.shape[1] != len(num_controls):
        raise ValueError(f"policies: expected (policy_len, {len(num_controls)}) arrays, found "
                         f"shape {first.shape}")
    horizon = int(first.shape[0])
    expected = _ecaif.construct_policies(num_controls, horizon, POLICY_LIST_LIMIT)
    same = len(expected) == len(policies) and all(
        np.shape(p) == e.shape and np.array_equal(np.asarray(p), e)
        for p, e in zip(policies, expected))
    if not same:
        raise _unsupported("policies", "a custom policy list; the core plans over every "
                           "policy of the horizon, in construct_policies order")
    return horizon
