"""Shared helpers of the Python package's tests: the pymdp fixtures read into numpy arrays as a
pymdp script would hold them (numpy object arrays of dense ndarrays)."""

import functools
import json
import pathlib

import numpy as np

FIXTURES = pathlib.Path(__file__).resolve().parents[1] / "testdata" / "pymdp"

# Every fixture of tests/testdata/pymdp/.
FIXTURE_NAMES = sorted(p.stem for p in FIXTURES.glob("*.json"))


def dense(spec):
    """Returns the float64 ndarray of a model-file array (dense "data" or sparse "nonzeros")."""
    shape = tuple(spec["shape"])
    if "data" in spec:
        return np.asarray(spec["data"], dtype=np.float64).reshape(shape)
    out = np.zeros(shape)
    if spec["nonzeros"]:
        entries = np.asarray(spec["nonzeros"], dtype=np.float64)
        out[tuple(entries[:, :-1].astype(np.int64).T)] = entries[:, -1]
    return out


def obj_array(arrays):
    """Returns a numpy object array of `arrays`, as pymdp's utils.obj_array makes them."""
    out = np.empty(len(arrays), dtype=object)
    for i, a in enumerate(arrays):
        out[i] = a
    return out


@functools.lru_cache(maxsize=None)
def concentrations(name):
    """Returns (pA, pB, pD) of fixture `name` as object arrays, each None when the file's model
    has no such key (that parameter is not learned)."""
    with open(FIXTURES / f"{name}.json") as f:
        model = json.load(f)["model"]
    pA = None if "pA" not in model else obj_array([dense(a) for a in model["pA"]])
    pB = None if "pB" not in model else obj_array([dense(b) for b in model["pB"]])
    pD = None if "pD" not in model else obj_array(
        [np.asarray(d, dtype=np.float64) for d in model["pD"]])
    return pA, pB, pD


@functools.lru_cache(maxsize=None)
def load(name):
    """Returns (fixture dict, A, B, C, D, E) of fixture `name`, A to D as object arrays."""
    with open(FIXTURES / f"{name}.json") as f:
        fixture = json.load(f)
    model = fixture["model"]
    A = obj_array([dense(a) for a in model["A"]])
    B = obj_array([dense(b) for b in model["B"]])
    C = obj_array([np.asarray(c, dtype=np.float64) for c in model["C"]])
    D = obj_array([np.asarray(d, dtype=np.float64) for d in model["D"]])
    E = None if model.get("E") is None else np.asarray(model["E"], dtype=np.float64)
    return fixture, A, B, C, D, E


def agent_arguments(fixture):
    """Returns the fixture's agent options as pymdp Agent keyword arguments (num_iter and
    dF_tol go into inference_params, which pymdp's Agent ignores)."""
    options = dict(fixture.get("agent", {}))
    params = {k: options.pop(k) for k in ("num_iter", "dF_tol") if k in options}
    if params:
        options["inference_params"] = params
    return options
