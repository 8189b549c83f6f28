"""The test functions of the scenarios (``[problem] function = ...``).

Each is a :class:`TestFunction` named like its scenario name with ``-``
written as ``_`` (``griewank_paper`` is ``griewank-paper``, eq. 25).
Calling one on an ``(n, d)`` array returns the ``n`` values of its rows;
on a 1-D point it returns a float. ``f.bounds(d)`` is the scenario box.
"""

from ._nepso import TestFunction, function_names

__all__ = ["TestFunction", "by_name", "names"]


def names() -> list:
    """The scenario names (with ``-``) of every function."""
    return list(function_names())


def by_name(name: str) -> TestFunction:
    """A function by its scenario name (``-`` or ``_``)."""
    return TestFunction(name.replace("_", "-"))


for _name in function_names():
    globals()[_name.replace("-", "_")] = TestFunction(_name)
    __all__.append(_name.replace("-", "_"))
del _name
