"""NEPSO and the other optimisers of the `nepso` reproduction, from Python.

* :class:`Optimizer`: one run of one method (canonical, variant1, variant2,
  variant3, nepso, cmaes, random) with ``ask``/``tell``, ``run`` and pickle.
* :mod:`nepso.functions`: the scenarios' test functions, vectorised.
* :mod:`nepso.biped`: one episode of the CPG biped on ODE, or many.
* :func:`run_seed`: the seed ``nepso run`` gives run ``r`` of a method.

Everything is computed by the Rust library; this package only binds it.
"""

from . import biped, functions
from ._nepso import ALGORITHMS, EvaluationCrashed, Optimizer, __version__, run_seed

__all__ = [
    "ALGORITHMS",
    "EvaluationCrashed",
    "Optimizer",
    "__version__",
    "biped",
    "functions",
    "run_seed",
]
