"""ecaif: Environment-Centric Active Inference on a C++ core exact to pymdp 0.0.7.1.

``from ecaif import Agent`` is a drop-in for ``from pymdp.agent import Agent`` (docs/python.md):
the same arguments, methods and attributes, computed by ecaif's core. ``Model`` and the
functions of ``ecaif._ecaif`` are the thin binding it calls. ``make`` turns a scenario case of
the cell into an environment with Gymnasium's conventions (``ecaif._env``).
"""

from . import _ecaif
from ._ecaif import Model, load_model_file
from .agent import Agent
from .env import make

__all__ = ["Agent", "Model", "load_model_file", "make"]
