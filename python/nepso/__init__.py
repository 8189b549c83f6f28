"""NEPSO and the other optimisers of the `nepso` reproduction, from Python.

* :class:`Optimizer`: one run of one method (canonical, variant1, variant2,
  variant3, nepso, cmaes, random) with ``ask``/``tell``, ``run`` and pickle.
  Every parameter has the paper's default (Table 5) and the profile is
  ``"paper-fit"`` unless ``profile="literal"``: ``Optimizer("nepso", bounds)``
  is NEPSO as the reproduction's best reading of the paper runs it.
* :mod:`nepso.functions`: the scenarios' test functions, vectorised.
* :mod:`nepso.biped`: one episode of the CPG biped on ODE, or many.
* :func:`run_seed`: the seed ``nepso run`` gives run ``r`` of a method;
  :func:`init_seed`: the seed of its initial swarm under paired seeding.
* :func:`profiles`: the profile names; ``DEFAULT_PROFILE`` is ``"paper-fit"``.

Everything is computed by the Rust library; this package only binds it.
"""

from . import functions

try:  # absent from an optimiser-only build (maturin build --no-default-features)
    from . import biped
except ImportError:  # pragma: no cover
    biped = None
from ._nepso import (
    ALGORITHMS,
    DEFAULT_PROFILE,
    EvaluationCrashed,
    Optimizer,
    __version__,
    init_seed,
    profiles,
    run_seed,
)

__all__ = [
    "ALGORITHMS",
    "DEFAULT_PROFILE",
    "EvaluationCrashed",
    "Optimizer",
    "__version__",
    "biped",
    "functions",
    "init_seed",
    "profiles",
    "run_seed",
]
