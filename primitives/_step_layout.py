"""Where a :class:`~primitives.stepper.DMPStepper`'s arrays live in its packed state.

The stepper keeps every per-dimension vector of a step as a row of one
``(VECTOR_ROWS, n_dims)`` array and the basis (centres, widths, the exponents'
scratch) as the rows of one ``(3, n_basis)`` array, so that the compiled step
(:func:`primitives._step_kernel.step`) takes five arrays rather than twenty-one:
numba types every argument on every call (about 0.14 us an array here: the
compiled call 3.8 -> 2.2 us). Its attributes (``_rows``, ``_y0``, ...) are views
of these rows, so the arithmetic reads the same numbers as with separate arrays.
No numba here: the stepper imports this at once and the kernels lazily.

The kernels take these numbers as constants when they are compiled, and numba's
cache (``cache=True``) does not notice a change in this file: after changing a
row, touch ``_step_kernel.py`` (or delete its ``__pycache__``) so that it is
compiled again. ``tests/primitives/test_stepper.py`` fails while the cache holds
the old rows (it builds the separate arrays from the rows here).
"""

from __future__ import annotations

#: The transition's rows: y, yd, a(x0), h da/dt(x0), a(x1), h da/dt(x1).
ROWS = 0
START = 6
GOAL = 7
SHAPE = 8
SHAPE_RATE = 9
INPUT = 10
INPUT_RATE = 11
OUT_Y = 12
OUT_YD = 13
#: The executed position of the step (read only with phase stopping on).
EXECUTED = 14
#: The end correction's goal, shortfall and velocity shortfall (read only when on).
FIX_GOAL = 15
SHORTFALL = 16
VELOCITY_SHORTFALL = 17
#: The input's constant part over the step, (2, n): K g held.
CONSTANT = 18
#: A held coupling's part of the input, (2, n), and zeros for none.
EXTRA = 20
NO_EXTRA = 22
VECTOR_ROWS = 24

#: Rows of the basis array.
CENTRES = 0
WIDTHS = 1
EXPONENT = 2
