r"""Integrate the equations of motion with SciPy's ``solve_ivp`` or the paper's classic RK4.

The integrated state is :math:`y = [q, \dot q, W_{in}, W_{diss}]` (10 entries): the paper's
coordinates and velocities, plus two quadratures for an exact energy account,
:math:`W_{in} = \int \sum P_{in}\,dt` (work of the active torques [J]) and
:math:`W_{diss} = \int \sum P_{diss}\,dt` (work dissipated by the dampers [J]). Along any exact
solution :math:`T + V - W_{in} + W_{diss}` is constant (:mod:`kneelig.forces`).

Default method: ``"LSODA"`` (``solve_ivp``) at ``rtol = 1e-8``, ``atol = 1e-9``. The paper's
landing is mildly stiff (the ligament's toe-to-linear spring and its 4000 N s/m damper act on
~60 kg in a few milliseconds, then the slow muscle-driven recovery follows); LSODA switches
between a non-stiff Adams and a stiff BDF formula as the solution asks, and among the
``solve_ivp`` methods it needs the fewest right-hand-side evaluations for that landing.

``solve_ivp`` steps LSODA from Python. kneelig hands it a lean subclass of its LSODA
(:mod:`kneelig.simulation.lsoda_stepping`: no wrappers around the right-hand side, the output
times read off LSODA's own interpolant in one vectorized pass): the same steps and the same
outputs to rounding, with less work around each step. ``"odeint"`` runs the same ODEPACK LSODA
through :func:`scipy.integrate.odeint`, whose stepping loop is compiled: about as many
evaluations and the same accuracy, in less time. It is an option, not the default, because
kneelig's design integrates with ``solve_ivp``. ``kneelig bench`` measures all of them (the
README's Benchmark section holds a run).

A model that has a Jacobian (:meth:`~kneelig.dynamics.chain.ChainModel.jacobian_function`: the
human model's) hands it to the implicit methods (:data:`IMPLICIT_METHODS`); the others, and the
paper's model, let the solver difference the right-hand side (its Jacobians then count among
the evaluations).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import ODEintWarning, odeint, solve_ivp

from .. import _checks
from ..dynamics.chain import ChainModel
from ..errors import IntegrationError, ParameterError
from . import lsoda_stepping
from .plausibility import warn as warn_implausible
from .result import SimulationResult

Array = NDArray[np.float64]

SOLVE_IVP_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
"""``solve_ivp`` methods kneelig accepts."""

METHODS = (*SOLVE_IVP_METHODS, "odeint", "RK4")
"""All methods: the solve_ivp ones, ODEPACK's LSODA through ``odeint``, and the paper's
fixed-step classic Runge-Kutta."""

IMPLICIT_METHODS = ("Radau", "BDF", "LSODA", "odeint")
"""The methods that take the model's Jacobian (:meth:`ChainModel.jacobian_function`), where it
has one (the human model); otherwise they difference the right-hand side themselves."""

DEFAULT_METHOD = "LSODA"
DEFAULT_RTOL = 1e-8
DEFAULT_ATOL = 1e-9
DEFAULT_OUTPUT_STEPS = ((2e-3, 1e-5), (50e-3, 1e-4), (math.inf, 1e-3))
"""The default output times: every 10 µs for the first 2 ms, every 0.1 ms until 50 ms, then
every 1 ms, as (until [s], spacing [s]) pairs. The impact transient is short: after a landing
from a height the vertical ground reaction peaks about 0.2 ms after the impact, and a 1 ms grid
reads that peak 7 % low; peaks of a result are the peaks of its samples."""
DEFAULT_MAX_EVALUATIONS = 5_000_000
"""The adaptive methods' default cap on right-hand-side evaluations, about 2 000 times what the
paper's 1-s landing needs; it stops a solver grinding on a far too stiff problem. RK4 is not
capped (its count is 4 t_end / step)."""
MAX_RTOL = 1e-2
"""The loosest relative tolerance accepted: at rtol = 10 the paper's landing drifts by 1.9 kJ
of its 2.4 kJ energy account."""
DEFAULT_RK4_STEP = 1e-5
"""The classic RK4's default fixed step [s]."""
ODEINT_MAX_STEPS = 100_000
"""The most steps ``"odeint"`` may take between two output times (the paper's landing takes
about 1 300 in all)."""


def state_derivative(model: ChainModel, *, fast: bool = True) -> Callable[[float, Array], Array]:
    r"""The right-hand side f(t, y) of the augmented state y = [q, qd, W_in, W_diss].

    .. math::

        \dot y = [\dot q,\ \ddot q(t, q, \dot q),\ \textstyle\sum P_{in},\ \sum P_{diss}]

    Parameters
    ----------
    model
        The landing model.
    fast
        ``model.state_derivative`` (the lean path, or a subclass's own dynamics); with
        ``False``, ``model.reference_state_derivative`` (the readable path).

    Returns
    -------
    callable
        ``f(t [s], y (10,)) -> dy/dt (10,)``, a new array on each call.
    """
    return model.state_derivative if fast else model.reference_state_derivative


def augmented_state(q: Array, qd: Array) -> Array:
    r"""The integrated state :math:`[q, \dot q, W_{in} = 0, W_{diss} = 0]` (10,) at the start."""
    return np.concatenate([q, qd, [0.0, 0.0]])


def _odeint(
    rhs: Callable[[float, Array], Array],
    y0: Array,
    times: Array,
    rtol: float,
    atol: float,
    jacobian: Callable[[float, Array], Array] | None = None,
) -> tuple[Array, int, str]:
    """ODEPACK's LSODA through :func:`scipy.integrate.odeint`: (ys at ``times``, nfev, message).

    ``odeint`` starts at ``times[0]``, so t = 0 is prepended when the output starts later;
    ``tcrit`` keeps it from evaluating beyond the last output time.
    """
    starts_at_zero = bool(times[0] == 0.0)
    grid = times if starts_at_zero else np.concatenate([[0.0], times])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ODEintWarning)  # its message is raised below instead
        ys, info = odeint(
            rhs,
            y0,
            grid,
            rtol=rtol,
            atol=atol,
            tcrit=grid[-1:],
            Dfun=jacobian,
            mxstep=ODEINT_MAX_STEPS,
            full_output=True,
            tfirst=True,
        )
    message = str(info["message"])
    if message != "Integration successful.":
        reached = np.asarray(info["tcur"], dtype=float)  # entries past the failure are garbage
        valid = reached[(reached > 0.0) & (reached <= grid[-1])]
        t_failed = float(valid.max()) if valid.size else 0.0
        raise IntegrationError(f"odeint: {message}", t_failed)
    evaluations = int(info["nfe"][-1]) if len(info["nfe"]) else 0
    return (ys if starts_at_zero else ys[1:]), evaluations, message


def check_integrator_options(
    t_end: float,
    *,
    method: str = DEFAULT_METHOD,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    t_eval: ArrayLike | None = None,
    step: float = DEFAULT_RK4_STEP,
    max_evaluations: int | None = DEFAULT_MAX_EVALUATIONS,
) -> tuple[float, float, float, float, Array]:
    """Check :func:`simulate`'s integration arguments (same names and defaults).

    Returns
    -------
    t_end, rtol, atol, step, times
        As floats, and the output times [s] (:func:`default_output_times` when ``t_eval`` is
        None).

    Raises
    ------
    ParameterError
        Naming the first bad argument.
    """
    t_end = _checks.positive("t_end", t_end)
    _checks.option("method", method, METHODS)
    rtol = _checks.positive("rtol", rtol)
    if rtol >= MAX_RTOL:
        raise ParameterError(
            "rtol",
            f"must be below {MAX_RTOL:g} (a looser tolerance gives no landing), got {rtol:g}",
        )
    atol = _checks.positive("atol", atol)
    step = _checks.positive("step", step)
    times = _output_times(t_end, t_eval)
    _checks.optional_integer("max_evaluations", max_evaluations)
    return t_end, rtol, atol, step, times


def _guarded(
    rhs: Callable[[float, Array], Array], max_evaluations: int | None
) -> Callable[[float, Array], Array]:
    """``rhs`` that fails (:class:`~kneelig.errors.IntegrationError`) on overflow or too long.

    It raises when the state diverges or the evaluations exceed ``max_evaluations``.

    The fast path computes on Python floats, whose ``**`` raises :class:`OverflowError` rather
    than returning inf. Handing inf back to the integrators is no cure (``solve_ivp``'s LSODA
    then keeps retrying without end), so the overflow stops the integration at once. The
    evaluation cap stops a solver that grinds on a far too stiff trial (a sweep or a fit can
    propose one), instead of letting it run for hours.
    """
    limit = max_evaluations if max_evaluations is not None else math.inf
    count = 0

    def guarded(t: float, y: Array) -> Array:
        nonlocal count
        count += 1
        if count > limit:
            raise IntegrationError.too_many_evaluations(int(limit), t)
        try:
            return rhs(t, y)
        except OverflowError:
            raise IntegrationError.overflow(t) from None

    return guarded


def default_output_times(t_end: float) -> Array:
    """The default output times [s] from 0 to ``t_end`` (:data:`DEFAULT_OUTPUT_STEPS`)."""
    pieces, start = [], 0.0
    for until, spacing in DEFAULT_OUTPUT_STEPS:
        stop = min(until, t_end)
        if stop > start:
            count = max(1, math.ceil((stop - start) / spacing - 1e-9))
            pieces.append(np.linspace(start, stop, count + 1)[:-1])
            start = stop
    return np.append(np.concatenate(pieces), t_end)


def _output_times(t_end: float, t_eval: ArrayLike | None) -> Array:
    if t_eval is None:
        return default_output_times(t_end)
    try:
        times = np.asarray(t_eval, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("t_eval", f"must be real times [s], got {t_eval!r}") from None
    if times.ndim != 1 or times.size < 2:
        raise ParameterError(
            "t_eval", f"must be a 1-D array of >= 2 times, got shape {times.shape}"
        )
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
        raise ParameterError("t_eval", "must be finite and strictly increasing")
    if times[0] < 0.0 or times[-1] > t_end * (1 + 1e-12):
        raise ParameterError("t_eval", f"must lie in [0, t_end = {t_end}] s")
    if times[-1] > t_end:  # within rounding of t_end (say, from np.arange): read as t_end
        times = np.minimum(times, t_end)
        if np.any(np.diff(times) <= 0):
            raise ParameterError("t_eval", f"has more than one time at t_end = {t_end} s")
    return times


def _classic_rk4(
    rhs: Callable[[float, Array], Array], y0: Array, times: Array, step: float
) -> tuple[Array, int]:
    """Fixed-step 4th-order Runge-Kutta; between outputs, equal steps no longer than ``step``."""
    ys = np.empty((times.size, y0.size))
    y = y0.copy()
    t = 0.0
    evaluations = 0
    targets = times if times[0] > 0.0 else times[1:]
    if times[0] == 0.0:
        ys[0] = y
    row = 1 if times[0] == 0.0 else 0
    for target in targets:
        substeps = max(1, math.ceil((target - t) / step - 1e-9))
        h = (target - t) / substeps
        for _ in range(substeps):
            k1 = rhs(t, y)
            k2 = rhs(t + h / 2, y + h / 2 * k1)
            k3 = rhs(t + h / 2, y + h / 2 * k2)
            k4 = rhs(t + h, y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += h
            evaluations += 4
            if not np.all(np.isfinite(y)):
                raise IntegrationError("the state became non-finite (try a smaller step)", t)
        t = float(target)
        ys[row] = y
        row += 1
    return ys, evaluations


def simulate(
    model: ChainModel,
    q0: ArrayLike,
    qd0: ArrayLike,
    t_end: float = 1.0,
    *,
    method: str = DEFAULT_METHOD,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    t_eval: ArrayLike | None = None,
    step: float = DEFAULT_RK4_STEP,
    max_evaluations: int | None = DEFAULT_MAX_EVALUATIONS,
    check_plausibility: bool = True,
) -> SimulationResult:
    """Simulate a landing from (q0, qd0) at t = 0 until ``t_end``.

    Parameters
    ----------
    model
        The landing model.
    q0, qd0
        Initial coordinates [rad, rad, rad, m] and velocities [rad/s, rad/s, rad/s, m/s],
        shape (4,) each, in the paper's coordinates (:mod:`kneelig.dynamics.coordinates`).
    t_end
        Final time [s], > 0.
    method
        One of :data:`METHODS`: a ``solve_ivp`` method (default ``"LSODA"``, stepped lean by
        :mod:`kneelig.simulation.lsoda_stepping`), ``"odeint"`` (the same ODEPACK LSODA with its
        compiled driver, faster) or ``"RK4"`` for the paper's fixed-step classic Runge-Kutta.
    rtol, atol
        Relative and absolute tolerances of the ``solve_ivp`` methods and ``"odeint"``, > 0.
    t_eval
        Output times [s] in [0, t_end], increasing; default :func:`default_output_times`
        (every 10 µs for the first 2 ms, every 0.1 ms to 50 ms, then every 1 ms).
    step
        The RK4's largest step [s], > 0 (ignored by the other methods).
    max_evaluations
        Cap on the right-hand-side evaluations of the adaptive methods (None: no cap); past
        it the integration fails with an :class:`~kneelig.errors.IntegrationError`.
    check_plausibility
        Warn (:class:`~kneelig.simulation.plausibility.PlausibilityWarning`, once) if the
        landing leaves physiological bounds; ``False`` skips the check (a fit's trials).

    Returns
    -------
    SimulationResult
        Trajectory and derived quantities.

    Raises
    ------
    ParameterError
        For bad input (a ``ValueError``), naming the argument.
    IntegrationError
        When the solver fails or the state becomes non-finite.
    """
    if not isinstance(model, ChainModel):
        raise ParameterError(
            "model", f"must be a LandingModel or HumanLandingModel, got {type(model).__name__}"
        )
    n = model.size
    q0, qd0 = _checks.state("q0", q0, n), _checks.state("qd0", qd0, n)
    t_end, rtol, atol, step, times = check_integrator_options(
        t_end,
        method=method,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        step=step,
        max_evaluations=max_evaluations,
    )
    cap = None if method == "RK4" else max_evaluations  # RK4's count is fixed by its step
    y0 = augmented_state(q0, qd0)
    lean = method == "LSODA" and lsoda_stepping.available()
    # the lean LSODA checks the cap and the overflow itself, per step
    rhs = state_derivative(model) if lean else _guarded(state_derivative(model), cap)
    jacobian = model.jacobian_function() if method in IMPLICIT_METHODS else None
    if lean:
        ys, evaluations, _, message = lsoda_stepping.integrate(
            rhs, y0, t_end, times, rtol=rtol, atol=atol, max_evaluations=cap, jacobian=jacobian
        )
    elif method == "RK4":
        ys, evaluations = _classic_rk4(rhs, y0, times, step)
        message = f"classic RK4 with fixed steps <= {step:g} s finished"
    elif method == "odeint":
        ys, evaluations, message = _odeint(rhs, y0, times, rtol, atol, jacobian)
    else:
        options = {} if jacobian is None else {"jac": jacobian}
        reached = [0.0]  # the last time evaluated [s], for a failure's message

        def tracked(t: float, y: Array) -> Array:
            reached[0] = t
            return rhs(t, y)

        try:
            solution = solve_ivp(
                tracked, (0.0, t_end), y0, method=method, t_eval=times, rtol=rtol, atol=atol,
                **options,
            )  # fmt: skip
        except ValueError as error:  # SciPy's own checks, e.g. "array must not contain infs"
            raise IntegrationError(f"{method}: {error}", reached[0]) from None
        if solution.status < 0:
            t_failed = float(np.asarray(solution.t)[-1]) if len(solution.t) else 0.0
            raise IntegrationError(f"{method}: {solution.message}", t_failed)
        ys, evaluations, message = solution.y.T, int(solution.nfev), str(solution.message)
    if not np.all(np.isfinite(ys)):
        bad = int(np.argmax(~np.all(np.isfinite(ys), axis=1)))
        raise IntegrationError(
            f"{method}: the state became non-finite although the solver reported {message!r}",
            float(times[bad]),
        )
    result = SimulationResult(
        model=model,
        t=times,
        q=ys[:, :n],
        qd=ys[:, n : 2 * n],
        torque_work=ys[:, 2 * n],
        dissipated_work=ys[:, 2 * n + 1],
        method=method,
        message=message,
        nfev=evaluations,
        rtol=None if method == "RK4" else rtol,
        atol=None if method == "RK4" else atol,
        step=step if method == "RK4" else None,
    )
    if check_plausibility:
        warn_implausible(result)
    return result
