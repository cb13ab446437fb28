r"""Compiled laws: a force element's law as machine code, for the human model's integrator.

The human model's landing evaluates its four force elements (ground, joint muscles, the knee's
bundles, the plateau) some 6 000 times a second of landing, and their Jacobian some 500 times.
As Python functions of floats they cost about 30 µs an evaluation and 180 µs a Jacobian; the
elements' compiled laws cost about a microsecond each. Each such law is an ordinary Python
function in its element's module, next to the readable law, with the signature

.. code-block:: text

    law(t, states, parameters, out) -> None

- ``t`` [s], a float;
- ``states``, shape (m, 2 n) or wider: m states ``[q, q̇, ...]`` (columns past 2 n ignored);
- ``parameters``, a float array (shape (k,)): the element's constants, packed by the element's
  :meth:`~kneelig.forces.ForceElement.compiled_kernel` in the order its law unpacks them;
- ``out``, shape (m, n + 2): the law *adds* its ``(Q_1 .. Q_n, P_in, P_diss)`` of each state
  to the matching row (a law that meets a NaN state sets its entries to NaN instead).

A helper the law calls is defined inside it (numba compiles such inner functions with it). It
loops over the states, so that a Jacobian's forward differences along an element's
coordinates are one call (:class:`~kneelig.dynamics.chain.JointSpaceDynamics`). :func:`compiled`
compiles it with `numba <https://numba.pydata.org>`_ (``njit``, IEEE arithmetic: a division by
zero gives inf or NaN as NumPy's does, no exception), on first use, and keeps the machine code
in numba's on-disk cache beside the module, so that later processes (a Dask worker, the next
test run) load it instead of compiling it (about a second for each law the first time).

numba keys a law's cached machine code on its own module's source: constants the law reads
from another module (the human model's coordinate indices, :mod:`kneelig.forces.human_layout`)
are frozen into it. After a change to such a module, delete the ``*.nbi`` and ``*.nbc`` files
in the laws' ``__pycache__`` folders; until then a model build refuses the stale laws (their
check against the readable laws fails), it does not use them.

numba does the job better than hand-written C or Cython would here: the law stays Python, one
copy, read and tested as Python, and needs no build step. When a model is built each compiled
law is checked against its element's readable law like any kernel, and over a batch of
states against each state alone (:func:`~kneelig.forces.base.check_kernel`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

CompiledLaw = Callable[[float, Array, Array, Array], None]
"""``law(t, states (m, >= 2 n), parameters (k,), out (m, n + 2)) -> None``, adding into out."""


Function = TypeVar("Function", bound=Callable[..., Any])


@functools.cache
def _compile(function: Callable[..., Any]) -> Callable[..., Any]:
    import numba  # imported on first use: the paper's model never needs it

    try:
        machine_code: Callable[..., Any] = numba.njit(cache=True, error_model="numpy", nogil=True)(
            function
        )
    except RuntimeError:  # no writable cache location (a read-only install and home)
        machine_code = numba.njit(error_model="numpy", nogil=True)(function)
    return machine_code


def compiled(function: Function) -> Function:
    """``function`` (a law, or another numeric helper of plain loops) compiled by numba.

    ``njit(cache=True, error_model="numpy", nogil=True)``, once a process; the machine code is
    cached on disk beside the function's module (or in numba's user-wide cache when that folder
    is read-only; with no writable place at all, it is compiled in each process instead).
    """
    return cast(Function, _compile(function))  # the same signature


SummedLaw = Callable[[float, Array, tuple[Array, ...], Array], None]
"""``summed(t, states, (parameters_1, ..., parameters_k), out) -> None``: k laws, one call."""


@functools.cache
def summed(laws: tuple[CompiledLaw, ...]) -> SummedLaw:
    """One compiled function that calls each of ``laws`` in turn, adding into the same ``out``.

    A model's right-hand side then pays numba's call overhead (about half a microsecond, more
    than a law's own arithmetic) once, not once a law. Its parameters are the laws' parameters
    as a tuple, in the order of ``laws``. The function is written for the number of laws (its
    source is a line per law) and compiled once a process for each tuple of laws; it is not
    cached on disk (it has no source file), and compiling it takes a fraction of a second.
    """
    import numba

    lines = [f"    law_{i}(t, states, parameters[{i}], out)" for i in range(len(laws))]
    source = "def summed(t, states, parameters, out):\n" + "\n".join(lines or ["    pass"])
    namespace: dict[str, Any] = {f"law_{i}": law for i, law in enumerate(laws)}
    exec(compile(source, "<kneelig.forces.compiled.summed>", "exec"), namespace)
    function: SummedLaw = numba.njit(error_model="numpy", nogil=True)(namespace["summed"])
    return function
