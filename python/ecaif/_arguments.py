"""The argument checks and conversions of ecaif.Agent (python/ecaif/agent.py).

Each function takes the arguments as the caller gave them and returns them converted (float64
arrays, int lists, the core's planner name), or raises ValueError naming the argument, with the
messages docs/python.md describes. Nothing here holds state; the Agent stores what they return.
"""

import numpy as np

from . import _ecaif

# The planner names of the ``planner`` keyword: the classic ones, and the two sophisticated ones
# (pymdp.legacy's search, which ``sophisticated=True`` selects, and the in-depth search).
PLANNERS = ("tree", "enumerate", "si_pymdp", "si")
SOPHISTICATED_PLANNERS = ("si_pymdp", "si")

# The values of the ``action_selection`` and ``sampling_mode`` arguments.
ACTION_SELECTIONS = ("deterministic", "stochastic")
SAMPLING_MODES = ("marginal", "full")

# The ``policies`` and ``E`` attributes, lists of one entry per policy, are built (on first use)
# up to this many policies: the core's own bound on enumerating policies.
POLICY_LIST_LIMIT = 10_000_000

# The Agent arguments a model file's options (or Agent.from_model_file's overrides) may set; "I"
# is the file's inductive prior, already computed.
MODEL_FILE_ARGUMENTS = frozenset({
    "policy_len", "gamma", "alpha", "use_utility", "use_states_info_gain",
    "use_param_info_gain", "action_selection", "sampling_mode", "planner", "max_policies",
    "lr_pA", "lr_pB", "lr_pD", "modalities_to_learn", "factors_to_learn", "sophisticated",
    "si_horizon", "si_policy_prune_threshold", "si_state_prune_threshold", "si_prune_penalty",
    "si_window", "si_reference", "prune_mass", "I"})


def obj_array(arrays):
    """Returns a 1-D numpy object array holding `arrays` (pymdp's utils.obj_array layout)."""
    out = np.empty(len(arrays), dtype=object)
    for i, a in enumerate(arrays):
        out[i] = a
    return out


def arrays(value, name):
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


def optional_obj_array(value, name):
    """Returns obj_array(arrays(value, name)), or None for None."""
    return None if value is None else obj_array(arrays(value, name))


def list_or_none(values):
    """Returns list(values), or None for None."""
    return None if values is None else list(values)


def unsupported(name, why):
    """Returns the ValueError for an argument the core does not support."""
    return ValueError(f"{name}: {why} (not supported by ecaif.Agent; see docs/python.md)")


def check_choice(name, value, choices):
    """Raises ValueError naming `name` unless `value` is one of `choices`."""
    if value not in choices:
        raise unsupported(name, f"{value!r}; expected one of {', '.join(map(repr, choices))}")


def check_inference_algo(inference_algo):
    """Raises ValueError unless `inference_algo` is "VANILLA" or None (no MMP, no other)."""
    if inference_algo not in (None, "VANILLA"):
        raise unsupported("inference_algo", f"{inference_algo!r}; only 'VANILLA' is")


def core_planner(planner, sophisticated, policy_len, policies):
    """Returns the core's planner name of the Agent's planner and sophisticated arguments:
    sophisticated=True with a classic planner selects pymdp.legacy's search ("si_pymdp").
    Raises ValueError when a sophisticated planner meets a policy_len (or policies) other
    than 1, as pymdp.legacy asserts."""
    kind = planner
    if sophisticated and planner in ("tree", "enumerate"):
        kind = "si_pymdp"
    if kind in SOPHISTICATED_PLANNERS:
        horizon = policy_len
        if policies is not None and len(policies) > 0:
            horizon = int(np.shape(policies[0])[0])
        if horizon != 1:
            raise ValueError(f"policy_len: sophisticated inference needs 1 (its depth is "
                             f"si_horizon), found {horizon}")
    return kind


def transitions(B):
    """Returns B as an object array of float64 arrays; raises ValueError naming B[f] when one
    is not [num_states, num_states, num_controls]."""
    B = obj_array(arrays(B, "B"))
    for f, b in enumerate(B):
        if b.ndim != 3:
            raise ValueError(f"B[{f}]: expected [num_states, num_states, num_controls], "
                             f"found shape {b.shape}")
    return B


def checked_num_controls(num_controls, b_controls):
    """Returns B's controls per factor, `b_controls`; raises ValueError when `num_controls`
    (None: not given) differs from them."""
    if num_controls is not None and list(num_controls) != b_controls:
        raise unsupported("num_controls", f"{list(num_controls)} differs from B's "
                          f"{b_controls}")
    return b_controls


def control_factors(control_fac_idx, num_controls):
    """Returns the controllable factors as ints: `control_fac_idx`, or for None every factor
    with more than one control. Raises ValueError naming control_fac_idx when an index is not
    a factor or names a factor with one control."""
    if control_fac_idx is None:
        return [f for f, n in enumerate(num_controls) if n > 1]
    factors = [int(f) for f in control_fac_idx]
    for f in factors:
        if not 0 <= f < len(num_controls) or num_controls[f] < 2:
            raise ValueError(f"control_fac_idx: factor {f} is not a factor with more "
                             f"than one control (num_controls {num_controls})")
    return factors


def preferences(C, num_obs):
    """Returns C as an object array of one vector per modality (zeros for None); raises
    ValueError naming C[m] for time-dependent (2-D) preferences."""
    if C is None:
        return obj_array([np.zeros(n) for n in num_obs])
    C = obj_array(arrays(C, "C"))
    for m, c in enumerate(C):
        if c.ndim != 1:
            raise unsupported(f"C[{m}]", f"time-dependent preferences (shape "
                              f"{c.shape}); give one vector per modality")
    return C


def initial_prior(D, pD, num_states):
    """Returns D as an object array: the given D, else norm(pD) when pD (an object array or
    None) is given, else uniform over each factor's `num_states`."""
    if D is not None:
        return obj_array(arrays(D, "D"))
    if pD is not None:
        return obj_array([d / d.sum(axis=0) for d in pD])
    return obj_array([np.full(n, 1.0 / n) for n in num_states])


def check_policies(policies, num_controls):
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
        raise unsupported("policies", "a custom policy list; the core plans over every "
                          "policy of the horizon, in construct_policies order")
    return horizon


def policy_prior(E, num_policies, max_policies):
    """Returns (E, E for the core): E as a float64 vector (None for None) and the prior the core
    needs, None when E is None or uniform (it changes nothing). Raises ValueError naming E when
    it has not one entry per policy, an entry <= 0, or is non-uniform above `max_policies`."""
    if E is None:
        return None, None
    E = np.asarray(E, dtype=np.float64)
    if E.ndim != 1 or E.size != num_policies:
        raise ValueError(f"E: expected one entry per policy ({num_policies}), "
                         f"found shape {E.shape}")
    if np.any(E <= 0):
        raise unsupported("E", "a prior with entries <= 0")
    if not np.any(E != E[0]):
        return E, None
    if num_policies > max_policies:
        raise ValueError(f"E: a non-uniform prior needs G of every policy, and "
                         f"{num_policies} policies exceed max_policies ({max_policies})")
    return E, E


def learning_indices(selections, rates):
    """Returns the indices to learn of each selection, None standing for "all".

    `selections` is ((name, value, count), ...) for modalities_to_learn and factors_to_learn,
    `rates` is ((name, rate), ...). Raises ValueError naming a selection that is neither "all"
    nor a list of indices in 0..count-1, or a rate that is not finite and >= 0.
    """
    out = []
    for name, value, count in selections:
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
    for name, rate in rates:
        if not (np.isfinite(rate) and rate >= 0):
            raise ValueError(f"{name}: expected a finite rate >= 0, found {rate!r}")
    return out


def check_sophisticated(si_horizon, si_policy_prune_threshold, si_state_prune_threshold,
                        si_prune_penalty, si_window):
    """Raises ValueError naming a sophisticated-inference setting out of range: a horizon that
    is not an int >= 1, a threshold outside [0, 1], a penalty not finite and >= 0, a window
    < 1."""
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


def checked_prune_mass(prune_mass):
    """Returns `prune_mass` ("auto" or a number in [0, 1)) as given; raises ValueError naming
    prune_mass for anything else."""
    if isinstance(prune_mass, str):
        if prune_mass != "auto":
            raise ValueError(f"prune_mass: expected a number in [0, 1) or 'auto', found "
                             f"{prune_mass!r}")
        return prune_mass
    if isinstance(prune_mass, bool) or not 0 <= prune_mass < 1:
        raise ValueError(f"prune_mass: expected a number in [0, 1) or 'auto', found "
                         f"{prune_mass!r}")
    return float(prune_mass)


def observation_indices(value, num_modalities):
    """Returns the observation `value` as a list of one int (or None) per modality; a single
    int stands for a one-modality observation. Raises ValueError naming observation[m] for an
    entry that is not an int index, or observation for the wrong number of entries."""
    if isinstance(value, (int, np.integer)):
        value = [value]
    obs = []
    for m, o in enumerate(tuple(value)):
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
