r"""DMPStepper: a DMP advanced one control step at a time, for a controller.

It satisfies ``world.wholebody.motion.MotionSource`` structurally (``primitives`` does
not
import ``world``): ``begin``, ``set_goal``, ``step``, ``n_dims``, ``phase``,
``finished``.

Phase stopping (Ijspeert et al. 2013, section 3.3): while the executed position
:math:`\tilde y` lags the planned :math:`y`, the phase slows,

.. math::

    \tau \dot x = -\frac{\alpha_x x}{1 + \alpha_{px} \lVert \tilde y - y \rVert^2},

so the forcing term waits for the robot. (Only the phase waits: the spring still
draws the plan towards the goal, as in Ijspeert et al.'s equations without their
extra coupling of the plan to the executed state.) Each step
uses the exact discretisation of :mod:`primitives._hold` with the lag held over the
step, so with no lag (or ``executed=None``) and no coupling the stepper reproduces
:meth:`primitives.dmp.DMP.rollout` at the same ``dt`` to rounding.

A coupling term adds an acceleration :math:`c(y, \dot y, x)` (e.g. repulsion from
an obstacle, Park et al. 2008), held constant over a step.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from primitives import _step_layout as L
from primitives._hold import Discretisation, discretise
from primitives.coupling import CouplingTerm
from primitives.dmp import DEFAULT_DT_S, DMP
from primitives.end_blend import EndCorrection
from primitives.errors import InvalidArgumentError, MotionNotStartedError
from primitives.trajectory import Trajectory

__all__ = ("DEFAULT_PHASE_STOP_GAIN", "DMPStepper", "coupled_rollout")

FloatArray = NDArray[np.float64]

#: :math:`\alpha_{px}` in [1/m^2]: a lag of 3.2 cm halves the phase speed, 10 cm
#: slows it elevenfold (the server's tracking error is a few millimetres).
DEFAULT_PHASE_STOP_GAIN: float = 1000.0

# "Nominal duration elapsed" test: relative slack on the end phase, for the
# rounding of a product of per-step decays.
_PHASE_END_SLACK = 1e-9


class DMPStepper:
    r"""Online execution of a :class:`primitives.dmp.DMP` (stateful).

    Args:
        dmp: the primitive.
        coupling: an optional coupling acceleration, called once per step.
        phase_stop_gain: :math:`\alpha_{px}` in [1/unit^2], >= 0 (0 disables
            phase stopping).
        end_at_goal: read the plan out with the correction that ends it at the
            goal, at rest, when the nominal duration has elapsed in phase time
            (:mod:`primitives.end_blend`; the shortfall is predicted at
            :meth:`begin` and :meth:`set_goal` by stepping a copy to the end);
            ``False`` gives the transformation system's own output.

    Raises:
        InvalidArgumentError: a negative or non-finite gain.
    """

    def __init__(
        self,
        dmp: DMP,
        *,
        coupling: CouplingTerm | None = None,
        phase_stop_gain: float = DEFAULT_PHASE_STOP_GAIN,
        end_at_goal: bool = True,
    ) -> None:
        self._end_at_goal = bool(end_at_goal)
        self._fix: EndCorrection | None = None
        self._fix_stale = False
        if not (math.isfinite(phase_stop_gain) and phase_stop_gain >= 0.0):
            raise InvalidArgumentError(
                f"phase_stop_gain must be finite and >= 0, got {phase_stop_gain}"
            )
        self._dmp = dmp
        self._coupling = coupling
        self._gain = float(phase_stop_gain)
        self._n = dmp.n_dims
        self._k = dmp.stiffness
        self._d = dmp.alpha_y
        self._alpha_x = dmp.alpha_x
        self._hoffmann = dmp.formulation == "hoffmann"
        # The packed state (primitives._step_layout): the attributes below are
        # views of its rows, the compiled step takes the two arrays whole.
        self._vec = np.zeros((L.VECTOR_ROWS, self._n))
        self._basis = np.empty((3, dmp.n_basis))
        self._centres: FloatArray = self._basis[L.CENTRES]
        self._widths: FloatArray = self._basis[L.WIDTHS]
        self._exponent: FloatArray = self._basis[L.EXPONENT]
        self._centres[:] = dmp.basis.centres
        self._widths[:] = dmp.basis.widths
        self._x_point = 1.0
        self._end_phase = math.exp(-dmp.alpha_x) * (1.0 + _PHASE_END_SLACK)
        # [W^T | 1]: one product gives the weighted sums and the normaliser.
        self._weights_aug = np.ascontiguousarray(
            np.concatenate([dmp.weights.T, np.ones((dmp.n_basis, 1))], axis=1)
        )
        self._sums = np.empty((2, self._weights_aug.shape[1]))
        self._started = False
        self._tau = dmp.duration_s
        self._x = 1.0
        vec = self._vec
        self._y0: FloatArray = vec[L.START]
        self._g: FloatArray = vec[L.GOAL]
        self._y0[:] = dmp.start
        self._g[:] = dmp.goal
        self._rows: FloatArray = vec[L.ROWS : L.ROWS + 6]
        self._s: FloatArray = vec[L.SHAPE]
        self._ds: FloatArray = vec[L.SHAPE_RATE]
        self._a: FloatArray = vec[L.INPUT]
        self._b: FloatArray = vec[L.INPUT_RATE]
        self._lagging: FloatArray = vec[L.EXECUTED]
        self._fix_rows: FloatArray = vec[L.FIX_GOAL : L.FIX_GOAL + 3]
        self._disc: Discretisation | None = None
        self._matrix = np.zeros((2, 6))
        self._hold_sum = np.zeros(2)
        self._constant: FloatArray = vec[L.CONSTANT : L.CONSTANT + 2]
        self._extra: FloatArray = vec[L.EXTRA : L.EXTRA + 2]
        self._no_extra: FloatArray = vec[L.NO_EXTRA : L.NO_EXTRA + 2]
        self._out: tuple[FloatArray, FloatArray] = (vec[L.OUT_Y], vec[L.OUT_YD])
        self._rate = 1.0
        # Imported here, not at the top: numba takes a while to import, and only a
        # process that steps motions needs it.
        from primitives import _step_kernel

        self._kernel = _step_kernel

    # ------------------------------------------------------------ MotionSource
    @property
    def n_dims(self) -> int:
        """Number of dimensions stepped."""
        return self._n

    @property
    def phase(self) -> float:
        """The phase in (0, 1]: 1 at :meth:`begin`, decaying towards 0."""
        return self._x

    @property
    def finished(self) -> bool:
        """Whether the nominal duration has elapsed in phase time."""
        return self._started and self._x <= self._end_phase

    def begin(
        self, start: NDArray[np.float64], goal: NDArray[np.float64], duration_s: float
    ) -> None:
        r"""(Re)start at rest at ``start`` towards ``goal`` over ``duration_s``.

        Args:
            start: start position ``(n_dims,)``.
            goal: goal position ``(n_dims,)``.
            duration_s: :math:`\tau` in [s], > 0.

        Raises:
            InvalidArgumentError: wrong shapes, non-finite values, bad duration.
        """
        duration = float(duration_s)
        if not (math.isfinite(duration) and duration > 0.0):
            raise InvalidArgumentError(f"duration_s must be > 0, got {duration_s}")
        self._y0[:] = self._vector(start, "start")
        self._g[:] = self._vector(goal, "goal")
        self._tau = duration
        self._x = 1.0
        self._rows[:] = 0.0
        self._rows[0] = self._y0
        self._disc = None
        self._point(1.0)
        self._rows[2] = self._a
        self._started = True
        self._rate = 1.0
        self._fix = None
        self._fix_stale = self._end_at_goal
        self._read_out()

    def set_goal(self, goal: NDArray[np.float64]) -> None:
        """Move the goal mid-motion; position and velocity stay continuous.

        Raises:
            MotionNotStartedError: before :meth:`begin`.
            InvalidArgumentError: wrong shape or non-finite values.
        """
        self._require_started()
        self._g[:] = self._vector(goal, "goal")
        self._refresh_inputs()
        self._rows[2] = self._a
        if self._disc is not None:
            self._constant[:] = np.multiply.outer(self._hold_sum, self._k * self._g)
        if self._end_at_goal:
            if self._disc is None:
                self._fix_stale = True
            else:
                self._predict_end()

    def step(
        self, dt_s: float, executed: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Advance by ``dt_s`` and return the planned position and velocity.

        Args:
            dt_s: the step in [s], > 0.
            executed: the position the robot reached ``(n_dims,)``; its distance
                from the plan slows the phase. ``None``: no phase stopping.

        Returns:
            ``(position, velocity)``, new arrays of shape ``(n_dims,)``.

        Raises:
            MotionNotStartedError: before :meth:`begin`.
            InvalidArgumentError: ``dt_s <= 0`` or ``executed`` of the wrong shape.
        """
        self._require_started()
        if self._disc is None or self._disc.dt_s != dt_s:
            self._set_step(dt_s)
        if self._fix_stale:
            self._predict_end()
        gain = 0.0
        if executed is not None and self._gain > 0.0:
            self._lagging[:] = self._vector(executed, "executed")
            gain = self._gain
        coupled = False
        if self._coupling is not None:
            coupled = True
            # Held over the step: enters like the constant part K g of the input.
            rows = self._rows
            accel = self._vector(self._coupling(rows[0], rows[1], self._x), "coupling")
            self._extra[:] = np.multiply.outer(
                self._hold_sum, self._tau * self._tau * accel
            )
        # The whole step compiled (primitives._step_kernel): the phase, the shape
        # at the new phase, the transition and the read-out, on the packed state
        # (the end correction's rows are read only when there is one).
        self._x, self._rate = self._kernel.step(
            self._x, dt_s, self._tau, self._alpha_x, gain, self._k, self._hoffmann,
            self._end_phase, self._fix is not None, coupled, self._vec,
            self._basis, self._weights_aug, self._sums, self._matrix,
        )  # fmt: skip
        self._x_point = self._x
        return self._out[0].copy(), self._out[1].copy()

    # ------------------------------------------------------------------ extras
    @property
    def position(self) -> NDArray[np.float64]:
        """Planned position ``(n_dims,)`` (a copy)."""
        return self._out[0].copy()

    @property
    def velocity(self) -> NDArray[np.float64]:
        """Planned velocity ``(n_dims,)`` (a copy)."""
        return self._out[1].copy()

    @property
    def acceleration(self) -> NDArray[np.float64]:
        """Planned acceleration ``(n_dims,)`` from the transformation system."""
        y, yd = self._rows[0], self._rows[1]
        w = self._k * self._g + self._a
        if self._coupling is not None:
            w = w + self._tau**2 * self._vector(
                self._coupling(y, yd, self._x), "coupling"
            )
        ydd = np.asarray((w - self._k * y - self._d * self._tau * yd) / self._tau**2)
        if self._fix is None:
            return ydd
        u, u_rate = self._normalised_time()
        _, _, corrected = self._fix.apply(u, u_rate, y, yd, ydd)
        assert corrected is not None
        return np.asarray(corrected)

    @property
    def goal(self) -> NDArray[np.float64]:
        """The current goal ``(n_dims,)`` (a copy)."""
        return self._g.copy()

    @property
    def duration_s(self) -> float:
        r"""The nominal duration :math:`\tau` in [s] of the current motion."""
        return self._tau

    @property
    def dims(self) -> tuple[str, ...]:
        """The dimension names."""
        return self._dmp.dims

    def __repr__(self) -> str:
        return (
            f"DMPStepper(dims={self._dmp.dims}, phase={self._x:.3f}, "
            f"started={self._started})"
        )

    # ----------------------------------------------------------------- helpers
    def _normalised_time(self) -> tuple[np.ndarray, float]:
        """``u`` (1 at the nominal end, in phase time) and ``du/dt`` now."""
        u = np.asarray(-math.log(self._x) / self._alpha_x)
        if self._x <= self._end_phase:
            u = np.asarray(max(1.0, float(u)))
        return u, self._rate / self._tau

    def _read_out(self) -> None:
        """The plan as read out: the state, with the end correction.

        The correction's goal and shortfalls are the packed state's rows (set
        with the correction); without one the kernel does not read them.
        """
        fix = self._fix_rows
        self._kernel.read_out(
            self._x, self._rate, self._tau, self._alpha_x, self._end_phase,
            self._rows, self._fix is not None, fix[0], fix[1], fix[2],
            self._out[0], self._out[1],
        )  # fmt: skip

    def _predict_end(self) -> None:
        """Step a copy, without the correction or phase stopping, to the nominal end."""
        self._fix_stale = False
        self._fix = None
        copy = DMPStepper(
            self._dmp, coupling=self._coupling, phase_stop_gain=0.0, end_at_goal=False
        )
        copy.begin(self._y0, self._g, self._tau)
        copy._rows[:] = self._rows
        copy._x = self._x
        copy._point(self._x)
        copy._rows[2] = copy._a
        dt = DEFAULT_DT_S if self._disc is None else self._disc.dt_s
        # The remaining phase time, stepped at dt, the last step landing on the end.
        remaining = self._tau * math.log(self._x / math.exp(-self._alpha_x))
        remaining /= self._alpha_x
        copy._step_to_end(dt, remaining, compiled=self._coupling is None)
        fix = EndCorrection(self._g.copy(), copy._rows[0], copy._rows[1], self._tau)
        self._fix = fix
        self._fix_rows[0] = fix.goal
        self._fix_rows[1] = fix.shortfall
        self._fix_rows[2] = fix.velocity_shortfall
        self._read_out()

    def _step_to_end(self, dt: float, remaining: float, *, compiled: bool) -> None:
        """Step ``remaining`` seconds at ``dt``, the last step landing on the end.

        ``compiled``: the full steps in one compiled loop (without coupling: the
        coupling is a Python callable), the same kernel calls as :meth:`step`
        makes, so the same numbers; then the Python loop for the rest.
        """
        if compiled and remaining > 1e-12 and remaining >= dt:
            if self._disc is None or self._disc.dt_s != dt:
                self._set_step(dt)
            self._x, remaining = self._kernel.advance_to(
                self._x, dt, remaining, self._tau, self._alpha_x, self._rows,
                self._matrix, self._constant, self._no_extra, self._centres,
                self._widths, self._weights_aug, self._exponent, self._sums,
                self._y0, self._g, self._k, self._hoffmann, self._s, self._ds,
                self._a, self._b, self._end_phase, self._out[0], self._out[1],
            )  # fmt: skip
            self._rate = 1.0
            self._x_point = self._x
        while remaining > 1e-12:
            h = min(dt, remaining)
            self.step(h)
            remaining -= h

    def _require_started(self) -> None:
        if not self._started:
            raise MotionNotStartedError("call begin(start, goal, duration_s) first")

    def _vector(self, value: ArrayLike, name: str) -> NDArray[np.float64]:
        array = np.asarray(value, dtype=np.float64)
        # math.isfinite per element: np.all(np.isfinite(...)) costs several
        # microseconds on three numbers, and this runs every control period.
        if array.shape != (self._n,) or not all(map(math.isfinite, array.tolist())):
            raise InvalidArgumentError(
                f"{name} must be {self._n} finite numbers, got shape {array.shape}"
            )
        return array

    def _set_step(self, dt_s: float) -> None:
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise InvalidArgumentError(f"dt_s must be finite and > 0, got {dt_s}")
        disc = discretise(self._k, self._d, self._tau, float(dt_s))
        self._disc = disc
        self._matrix[:, :2] = disc.transition
        self._matrix[:, 2:] = disc.gains.T
        self._hold_sum = disc.gains[0] + disc.gains[2]
        self._constant[:] = np.multiply.outer(self._hold_sum, self._k * self._g)

    def _point(self, x: float) -> None:
        """Evaluate the shape at phase ``x`` and the input parts built from it."""
        self._kernel.point(
            x, self._centres, self._widths, self._weights_aug, self._exponent,
            self._sums, self._y0, self._g, self._k, self._hoffmann, self._s,
            self._ds, self._a, self._b,
        )  # fmt: skip
        self._x_point = x

    def _refresh_inputs(self) -> None:
        """Recompute ``a`` and ``b = da/dx`` at the cached point (goal changed)."""
        self._kernel.refresh(
            self._x_point, self._s, self._ds, self._y0, self._g, self._k,
            self._hoffmann, self._a, self._b,
        )  # fmt: skip


def coupled_rollout(
    dmp: DMP,
    coupling: CouplingTerm,
    *,
    start: ArrayLike | None = None,
    goal: ArrayLike | None = None,
    duration: float | None = None,
    dt: float | None = None,
    end_at_goal: bool = True,
) -> Trajectory:
    r"""The whole motion with an external coupling term, stepped (a Python loop).

    Without coupling, :meth:`primitives.dmp.DMP.rollout` solves the motion in one
    pass; the two agree to rounding for a zero coupling.

    Args:
        dmp: the primitive.
        coupling: the coupling acceleration, called every step.
        start: start position ``(n_dims,)`` (default: the demonstrated one).
        goal: goal position ``(n_dims,)`` (default: the demonstrated one).
        duration: :math:`\tau` in [s] (default: the demonstrated duration).
        dt: sample spacing in [s] (default :data:`primitives.dmp.DEFAULT_DT_S`).
        end_at_goal: end at the goal, at rest, at the nominal duration.

    Returns:
        The trajectory, starting at ``t = 0`` at rest.

    Raises:
        InvalidArgumentError: a shape is wrong, a value not finite, or a time not
            positive.
    """
    # The uncoupled rollout validates the arguments and gives the time grid.
    t = dmp.rollout(start, goal, duration, dt, end_at_goal=False).t
    y0 = dmp.start if start is None else np.asarray(start, dtype=np.float64)
    g = dmp.goal if goal is None else np.asarray(goal, dtype=np.float64)
    tau = dmp.duration_s if duration is None else float(duration)
    step_s = DEFAULT_DT_S if dt is None else float(dt)
    stepper = DMPStepper(dmp, coupling=coupling, end_at_goal=end_at_goal)
    stepper.begin(y0, g, tau)
    y = np.empty((t.size, dmp.n_dims))
    yd = np.empty_like(y)
    ydd = np.empty_like(y)
    y[0], yd[0] = y0, 0.0
    ydd[0] = stepper.acceleration
    for k in range(1, t.size):
        y[k], yd[k] = stepper.step(step_s)
        ydd[k] = stepper.acceleration
    return Trajectory(t=t, y=y, yd=yd, ydd=ydd, dims=dmp.dims)
