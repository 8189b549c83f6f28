"""The 10-DOF CPG biped of the paper on ODE: one episode (``evaluate``) or
many in parallel (``evaluate_many``), scored by the two-stage fitness.

``params`` is a dict like the ``[params]`` table of a parameter file
(``scenarios/gaits/*.toml``); ``config`` a dict like its ``[biped]`` table.
"""

from ._nepso import evaluate, evaluate_many, parameter_bounds, parameter_names, set_timeout

__all__ = ["evaluate", "evaluate_many", "parameter_bounds", "parameter_names", "set_timeout"]
