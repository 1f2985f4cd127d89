"""The parameter learning of ecaif.Agent (python/ecaif/agent.py): pymdp 0.0.7.1's update_A,
update_B and update_D, and the model arrays A, B, pA and pB read back from the core model.

``Learning`` is the base class of ecaif.Agent that holds these methods; it has no constructor
and relies on the attributes the Agent sets: ``_model`` (the core model, changed in place by
the updates, core/learning.h), ``_dense`` (the cache of dense arrays by name), ``qs``,
``action``, ``pD``, ``D``, the sizes (``num_obs``, ``num_states``, ``num_controls``,
``num_modalities``, ``num_factors``), the selections ``modalities_to_learn`` and
``factors_to_learn`` and the rates ``lr_pA``, ``lr_pB``, ``lr_pD``.
"""

import numpy as np

from ._arguments import arrays, learning_indices, obj_array, observation_indices, unsupported

# update_A and update_B return the new concentrations (as pymdp does) when the dense array has at
# most this many entries, else None: the paper's 3375-state B would take 1.8 GB per call. The
# attributes pA and pB are always there, built on first access.
DENSE_RETURN_LIMIT = 10_000_000


def _model_property(name, doc, why):
    """Returns the property `name` (A, B, pA or pB) of the Agent: read from the dense arrays
    (Agent._dense_array), and refused on assignment with ValueError naming it, for `why`."""

    def get(self):
        return self._dense_array(name)

    def refuse(self, value):
        raise unsupported(name, why)

    return property(get, refuse, doc=doc)


_NEW_MODEL = "changing the model after construction; make a new Agent"
_NEW_CONCENTRATIONS = "changing the concentrations after construction"


class Learning:
    """The learning methods and model attributes of ecaif.Agent (see the module)."""

    A = _model_property("A", """The likelihood, an object array of [num_obs, num_states...]
        float64 arrays: as given, or norm(pA) after learning (read from the core on first access
        after an update).""", _NEW_MODEL)
    B = _model_property("B", """The transitions, an object array of [n, n, num_controls] float64
        arrays: as given, or norm(pB) after learning (read from the core on first access after
        an update).""", _NEW_MODEL)
    pA = _model_property("pA", """The Dirichlet concentrations of A (shaped like A), or None
        when A is not learned.""", _NEW_CONCENTRATIONS)
    pB = _model_property("pB", """The Dirichlet concentrations of B (shaped like B), or None
        when B is not learned.""", _NEW_CONCENTRATIONS)

    def _dense_array(self, name):
        """Returns the object array of `name` (A, B, pA or pB): the cached one, else the core
        model's, converted to dense arrays (None for concentrations the model has not)."""
        if name not in self._dense:
            values = getattr(self._model, name)
            self._dense[name] = None if values is None else obj_array(values)
        return self._dense[name]

    def _learned(self, *names):
        """Forgets the cached dense arrays of `names`, which an update has changed."""
        for name in names:
            self._dense.pop(name, None)

    def update_A(self, obs):
        """pymdp's update_A: for every modality to learn, pA[m] += lr_pA * onehot(obs[m]) x qs
        (the posterior just inferred) where A[m] > 0, then A = norm(pA). Returns the new pA (an
        object array; None when it has more than DENSE_RETURN_LIMIT entries, see the pA
        attribute). Raises ValueError without pA, or on a bad observation."""
        if not self._model.has_pA:
            raise ValueError("update_A: the agent has no pA (pass pA to learn A)")
        obs = observation_indices(obs, self.num_modalities)
        modalities, _ = self._learning_indices()
        self._model.learn_A(obs, arrays(self.qs, "qs"), float(self.lr_pA), modalities)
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
        self._model.learn_B(arrays(self.qs, "qs"), arrays(qs_prev, "qs_prev"), action,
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
        self._model.learn_D(arrays(qs_t0, "qs_t0"), float(self.lr_pD), factors)
        self.pD = obj_array(self._model.pD)
        self.D = obj_array(self._model.D)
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
        return learning_indices(
            (("modalities_to_learn", self.modalities_to_learn, self.num_modalities),
             ("factors_to_learn", self.factors_to_learn, self.num_factors)),
            tuple((name, getattr(self, name)) for name in ("lr_pA", "lr_pB", "lr_pD")))
