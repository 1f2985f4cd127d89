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

import warnings

import numpy as np

from . import _ecaif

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

# update_A and update_B return the new concentrations (as pymdp does) when the dense array has at
# most this many entries, else None: the paper's 3375-state B would take 1.8 GB per call. The
# attributes pA and pB are always there, built on first access.
DENSE_RETURN_LIMIT = 10_000_000

# The planner names of the ``planner`` keyword: the classic ones, and the two sophisticated ones
# (pymdp.legacy's search, which ``sophisticated=True`` selects, and the in-depth search).
_PLANNERS = ("tree", "enumerate", "si_pymdp", "si")
_SOPHISTICATED_PLANNERS = ("si_pymdp", "si")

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
    planners: the same numbers within 1e-9), ``components`` (the joint state's component sizes,
    core/component_layout.h; None finds them in A, docs/python.md) and ``max_policies`` (G and
    q_pi are returned up to this many policies, DEFAULT_MAX_POLICIES = 10 million; above it
    infer_policies returns (None, None) and only marginal sampling works; pass a larger one to
    get them, as pymdp would).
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
        H=None,
        sophisticated=False,
        si_horizon=3,
        si_policy_prune_threshold=1 / 16,
        si_state_prune_threshold=1 / 16,
        si_prune_penalty=512,
        ii_depth=10,
        ii_threshold=1 / 16,
        planner="tree",
        si_window=16.0,
        si_reference=False,
        components=None,
        max_policies=DEFAULT_MAX_POLICIES,
    ):
        # what the core does not do
        if inference_algo not in (None, "VANILLA"):
            raise _unsupported("inference_algo", f"{inference_algo!r}; only 'VANILLA' is")
        _check_choice("action_selection", action_selection, ("deterministic", "stochastic"))
        _check_choice("sampling_mode", sampling_mode, ("marginal", "full"))
        _check_choice("planner", planner, _PLANNERS)
        self._core_planner = _core_planner(planner, sophisticated, policy_len, policies)

        # the model, as pymdp's attributes
        A = _obj_array(_arrays(A, "A"))
        B = _obj_array(_arrays(B, "B"))
        for f, b in enumerate(B):
            if b.ndim != 3:
                raise ValueError(f"B[{f}]: expected [num_states, num_states, num_controls], "
                                 f"found shape {b.shape}")
        self.num_obs = [int(a.shape[0]) for a in A]
        self.num_modalities = len(self.num_obs)
        self.num_states = [int(b.shape[0]) for b in B]
        self.num_factors = len(self.num_states)
        b_controls = [int(b.shape[2]) for b in B]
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
        pA = None if pA is None else _obj_array(_arrays(pA, "pA"))
        pB = None if pB is None else _obj_array(_arrays(pB, "pB"))
        self.pD = None if pD is None else _obj_array(_arrays(pD, "pD"))
        if D is not None:
            self.D = _obj_array(_arrays(D, "D"))
        elif self.pD is not None:
            self.D = _obj_array([d / d.sum(axis=0) for d in self.pD])
        else:
            self.D = _obj_array([np.full(n, 1.0 / n) for n in self.num_states])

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

        self._model = _ecaif.Model(list(A), list(B), list(self.C), list(self.D), E_core,
                                   components, pA=_list_or_none(pA), pB=_list_or_none(pB),
                                   pD=_list_or_none(self.pD))
        self._C_used = [np.array(c) for c in self.C]
        # the dense A, B, pA, pB as given, until learning changes them
        self._dense = {"A": A, "B": B, "pA": pA, "pB": pB}

        # sophisticated inference and inductive planning (pymdp.legacy's H, I)
        self._set_sophisticated(sophisticated, si_horizon, si_policy_prune_threshold,
                                si_state_prune_threshold, si_prune_penalty, si_window,
                                si_reference)
        self.H = None if H is None else _obj_array(_arrays(H, "H"))
        self.I = None
        if self.H is not None:
            if self._core_planner not in _SOPHISTICATED_PLANNERS:
                raise _unsupported("H", "inductive planning with the classic planners; it "
                                   "needs sophisticated=True or planner='si'")
            self.I = _obj_array(_ecaif.backwards_induction(self._model, list(self.H),
                                                           float(ii_threshold), int(ii_depth)))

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
        self._learning_indices()  # checks the selections now, as ValueError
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

    # --- the model, read back from the core after learning ---

    @property
    def A(self):
        """The likelihood, an object array of [num_obs, num_states...] float64 arrays: as given,
        or norm(pA) after learning (read from the core on first access after an update)."""
        return self._dense_array("A")

    @A.setter
    def A(self, value):
        raise _unsupported("A", "changing the model after construction; make a new Agent")

    @property
    def B(self):
        """The transitions, an object array of [n, n, num_controls] float64 arrays: as given, or
        norm(pB) after learning (read from the core on first access after an update)."""
        return self._dense_array("B")

    @B.setter
    def B(self, value):
        raise _unsupported("B", "changing the model after construction; make a new Agent")

    @property
    def pA(self):
        """The Dirichlet concentrations of A (shaped like A), or None when A is not learned."""
        return self._dense_array("pA")

    @pA.setter
    def pA(self, value):
        raise _unsupported("pA", "changing the concentrations after construction")

    @property
    def pB(self):
        """The Dirichlet concentrations of B (shaped like B), or None when B is not learned."""
        return self._dense_array("pB")

    @pB.setter
    def pB(self, value):
        raise _unsupported("pB", "changing the concentrations after construction")

    def _dense_array(self, name):
        """Returns the object array of `name` (A, B, pA or pB): the cached one, else the core
        model's, converted to dense arrays (None for concentrations the model has not)."""
        if name not in self._dense:
            arrays = getattr(self._model, name)
            self._dense[name] = None if arrays is None else _obj_array(arrays)
        return self._dense[name]

    def _learned(self, *names):
        """Forgets the cached dense arrays of `names`, which an update has changed."""
        for name in names:
            self._dense.pop(name, None)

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
        result = _ecaif.infer_policies(
            self._model, list(self.qs), self._horizon, float(self.gamma),
            bool(self.use_utility), bool(self.use_states_info_gain), self._core_planner,
            self._max_policies, use_param_info_gain=bool(self.use_param_info_gain),
            si_horizon=int(self.si_horizon),
            si_policy_prune_threshold=float(self.si_policy_prune_threshold),
            si_state_prune_threshold=float(self.si_state_prune_threshold),
            si_prune_penalty=float(self.si_prune_penalty), si_window=float(self.si_window),
            si_reference=bool(self.si_reference),
            inductive=[] if self.I is None else list(self.I))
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
        """pymdp's update_A: for every modality to learn, pA[m] += lr_pA * onehot(obs[m]) x qs
        (the posterior just inferred) where A[m] > 0, then A = norm(pA). Returns the new pA (an
        object array; None when it has more than DENSE_RETURN_LIMIT entries, see the pA
        attribute). Raises ValueError without pA, or on a bad observation."""
        if not self._model.has_pA:
            raise ValueError("update_A: the agent has no pA (pass pA to learn A)")
        obs = _observation(obs, self.num_modalities)
        modalities, _ = self._learning_indices()
        self._model.learn_A(obs, _arrays(self.qs, "qs"), float(self.lr_pA), modalities)
        self._learned("A", "pA")
        return self._returned("pA")

    def update_B(self, qs_prev):
        """pymdp's update_B: for every factor to learn, with u the last action's control,
        pB[f][:, :, u] += lr_pB * outer(qs[f], qs_prev[f]) where B[f][:, :, u] > 0, then
        B = norm(pB). Call it after infer_states and before sample_action, as pymdp needs.
        Returns the new pB (None above DENSE_RETURN_LIMIT entries). Raises ValueError without
        pB, before the first action, or on a bad qs_prev."""
        if not self._model.has_pB:
            raise ValueError("update_B: the agent has no pB (pass pB to learn B)")
        if self.action is None:
            raise ValueError("update_B: no action yet (the update learns the transition under "
                             "the last action)")
        _, factors = self._learning_indices()
        action = [int(a) for a in np.asarray(self.action).ravel()]
        self._model.learn_B(_arrays(self.qs, "qs"), _arrays(qs_prev, "qs_prev"), action,
                            float(self.lr_pB), factors)
        self._learned("B", "pB")
        return self._returned("pB")

    def update_D(self, qs_t0=None):
        """pymdp's update_D: for every factor to learn, pD[f] += lr_pD * qs_t0[f] where
        pD[f] > 0, then D = norm(pD) for every factor. qs_t0 None takes qs_hist[0] (with
        save_belief_hist). Returns the new pD. Raises ValueError without pD or qs_t0."""
        if self.pD is None:
            raise ValueError("update_D: the agent has no pD (pass pD to learn D)")
        if qs_t0 is None:
            if not getattr(self, "qs_hist", None):
                raise ValueError("update_D: qs_t0 must be passed, or save_belief_hist set and "
                                 "a belief inferred")
            qs_t0 = self.qs_hist[0]
        _, factors = self._learning_indices()
        self._model.learn_D(_arrays(qs_t0, "qs_t0"), float(self.lr_pD), factors)
        self.pD = _obj_array(self._model.pD)
        self.D = _obj_array(self._model.D)
        return self.pD

    # --- helpers ---

    def _returned(self, name):
        """Returns the concentrations `name` (pA or pB) as update_A / update_B return them: the
        object array, or None when it has more than DENSE_RETURN_LIMIT entries."""
        joint = int(np.prod(self.num_states))
        if name == "pA":
            entries = sum(n * joint for n in self.num_obs)
        else:
            entries = sum(n * n * u for n, u in zip(self.num_states, self.num_controls))
        if entries > DENSE_RETURN_LIMIT:
            return None
        return self._dense_array(name)

    def _learning_indices(self):
        """Returns (modalities, factors) to learn, None standing for "all"; raises ValueError
        naming modalities_to_learn or factors_to_learn when one is neither "all" nor a list of
        valid indices, and naming a rate that is not finite and >= 0."""
        out = []
        for name, count in (("modalities_to_learn", self.num_modalities),
                            ("factors_to_learn", self.num_factors)):
            value = getattr(self, name)
            if isinstance(value, str) and value == "all":
                out.append(None)
                continue
            try:
                indices = [int(i) for i in value]
            except (TypeError, ValueError):
                raise ValueError(f"{name}: expected 'all' or a list of indices, found "
                                 f"{value!r}") from None
            if any(not 0 <= i < count for i in indices):
                raise ValueError(f"{name}: expected indices in 0..{count - 1}, found {indices}")
            out.append(indices)
        for name in ("lr_pA", "lr_pB", "lr_pD"):
            rate = getattr(self, name)
            if not (np.isfinite(rate) and rate >= 0):
                raise ValueError(f"{name}: expected a finite rate >= 0, found {rate!r}")
        return out[0], out[1]

    def _set_sophisticated(self, sophisticated, si_horizon, si_policy_prune_threshold,
                           si_state_prune_threshold, si_prune_penalty, si_window, si_reference):
        """Stores the sophisticated-inference settings, as pymdp.legacy's attributes, checked:
        raises ValueError naming a horizon < 1, a threshold outside [0, 1], a negative penalty
        or a window < 1."""
        self.sophisticated = self._core_planner in _SOPHISTICATED_PLANNERS
        if int(si_horizon) != si_horizon or si_horizon < 1:
            raise ValueError(f"si_horizon: expected an int >= 1, found {si_horizon!r}")
        for name, value in (("si_policy_prune_threshold", si_policy_prune_threshold),
                            ("si_state_prune_threshold", si_state_prune_threshold)):
            if not 0 <= value <= 1:
                raise ValueError(f"{name}: expected a value in [0, 1], found {value!r}")
        if not (np.isfinite(si_prune_penalty) and si_prune_penalty >= 0):
            raise ValueError(f"si_prune_penalty: expected a finite value >= 0, found "
                             f"{si_prune_penalty!r}")
        if not si_window >= 1:
            raise ValueError(f"si_window: expected a value >= 1, found {si_window!r}")
        self.si_horizon = si_horizon
        self.si_policy_prune_threshold = si_policy_prune_threshold
        self.si_state_prune_threshold = si_state_prune_threshold
        self.si_prune_penalty = si_prune_penalty
        self.si_window = si_window
        self.si_reference = bool(si_reference)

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
                                    "use_states_info_gain", "use_param_info_gain",
                                    "action_selection", "sampling_mode", "planner",
                                    "max_policies", "lr_pA", "lr_pB", "lr_pD",
                                    "modalities_to_learn", "factors_to_learn", "sophisticated",
                                    "si_horizon", "si_policy_prune_threshold",
                                    "si_state_prune_threshold", "si_prune_penalty",
                                    "si_window", "si_reference", "I"}
        if unknown:
            raise ValueError(f"from_model_file: unsupported arguments {sorted(unknown)}")
        _check_choice("action_selection", arguments.get("action_selection", "deterministic"),
                      ("deterministic", "stochastic"))
        self.planner = arguments.get("planner", "tree")
        _check_choice("planner", self.planner, _PLANNERS)
        self.policy_len = int(arguments.get("policy_len", 1))
        self._core_planner = _core_planner(self.planner, arguments.get("sophisticated", False),
                                           self.policy_len, None)
        self._model = model
        # A, B, pA and pB are read from the core (dense) on first access
        self._dense = {}
        self.num_obs = list(model.num_obs)
        self.num_modalities = len(self.num_obs)
        self.num_states = list(model.num_states)
        self.num_factors = len(self.num_states)
        self.num_controls = list(model.num_controls)
        self.control_fac_idx = [f for f, n in enumerate(self.num_controls) if n > 1]
        self._horizon = self.policy_len
        self._max_policies = int(arguments.get("max_policies", DEFAULT_MAX_POLICIES))
        self._policies = None
        self._E = None
        self.num_policies = _ecaif.num_policies(self.num_controls, self._horizon)
        self.gamma = arguments.get("gamma", 16.0)
        self.alpha = arguments.get("alpha", 16.0)
        self.use_utility = arguments.get("use_utility", True)
        self.use_states_info_gain = arguments.get("use_states_info_gain", True)
        self.use_param_info_gain = arguments.get("use_param_info_gain", False)
        self.action_selection = arguments.get("action_selection", "deterministic")
        self.sampling_mode = arguments.get("sampling_mode", "marginal")
        self.modalities_to_learn = arguments.get("modalities_to_learn", "all")
        self.factors_to_learn = arguments.get("factors_to_learn", "all")
        self.lr_pA = arguments.get("lr_pA", 1.0)
        self.lr_pB = arguments.get("lr_pB", 1.0)
        self.lr_pD = arguments.get("lr_pD", 1.0)
        self._learning_indices()
        self._set_sophisticated(arguments.get("sophisticated", False),
                                arguments.get("si_horizon", 3),
                                arguments.get("si_policy_prune_threshold", 1 / 16),
                                arguments.get("si_state_prune_threshold", 1 / 16),
                                arguments.get("si_prune_penalty", 512),
                                arguments.get("si_window", 16.0),
                                arguments.get("si_reference", False))
        self.H = None
        self.I = None if arguments.get("I") is None else _obj_array(arguments["I"])
        self.pD = None if model.pD is None else _obj_array(model.pD)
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


def _list_or_none(arrays):
    """Returns list(arrays), or None for None."""
    return None if arrays is None else list(arrays)


def _core_planner(planner, sophisticated, policy_len, policies):
    """Returns the core's planner name of the Agent's planner and sophisticated arguments:
    sophisticated=True with a classic planner selects pymdp.legacy's search ("si_pymdp").
    Raises ValueError when a sophisticated planner meets a policy_len (or policies) other
    than 1, as pymdp.legacy asserts."""
    kind = planner
    if sophisticated and planner in ("tree", "enumerate"):
        kind = "si_pymdp"
    if kind in _SOPHISTICATED_PLANNERS:
        horizon = policy_len
        if policies is not None and len(policies) > 0:
            horizon = int(np.shape(policies[0])[0])
        if horizon != 1:
            raise ValueError(f"policy_len: sophisticated inference needs 1 (its depth is "
                             f"si_horizon), found {horizon}")
    return kind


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
