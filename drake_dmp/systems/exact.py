"""The DMP's linear parts as C++ systems, stepped exactly (the ``step="exact"`` mode of the builder).

The transformation system (2.3/2.12) is linear in its state ``z = (y, v)`` with inputs goal and
forcing: ``dz/dt = A z + B (g, F)``, ``A``/``B`` from the coefficients of
:func:`drake_dmp.dmp.dynamics.affine_coefficients` (the one formula).  Over a step ``dt`` the
forcing is held second-order (the parabola through ``F`` at the phases of the step's start,
middle and end) and the goal zero-order, so ``z_{k+1} = Ad z_k + Bg g + B0 F_k + Bm F_{k+1/2} +
B1 F_{k+1}`` exactly: the matrices are the top
rows of ``expm`` of the augmented generator.  That map is a discrete :class:`~pydrake.systems.primitives.AffineSystem` evaluated in C++, whose
state outputs have no direct feedthrough; a stateless one gives the acceleration.  The position
part may take a coupling acceleration ``c`` (:mod:`drake_dmp.dmp.coupling`) as one more input,
held over the step: ``dv/dt`` gains ``+ c`` and the step map ``+ Bc c_k``.

The phase step is the closed form 2.5, ``x(t_k + s) = x_k exp(-alpha_x s / tau')``: without
phase stopping a C++ discrete :class:`~pydrake.systems.primitives.LinearSystem`
(:func:`canonical_linear`), with it a :class:`~pydrake.systems.primitives.SymbolicVectorSystem`
(:func:`canonical_stopping`, the Python formulas on symbolic variables, evaluated in C++) whose
state is the phase's equivalent time.  The forcing at the three phases of a step
(:data:`STEP_FRACTIONS`) comes from C++ :class:`~pydrake.systems.primitives.BarycentricMeshSystem`
tables: without phase stopping the three values tabulated against ``x_k`` at the phases of the
steps (:func:`forcing_table`, exact there); with it ``F`` tabulated at every half step of the
equivalent time (:func:`phase_table`, exact while the phase is not stopped, linear in that time
between knots), read at the step's middle and end, the start held from the previous step's end.
A goal input scales unscaled tables in C++ (:func:`goal_forcing`: a matrix affine in the goal
times the tables' outputs) when the model's spatial scaling is affine in the goal
(:func:`affine_scaling`); otherwise (rotodilation)
:class:`.forcing.ForcingTerm` evaluates the forcing in Python once per step.
"""

from __future__ import annotations

import functools

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.math import BarycentricMesh
from pydrake.symbolic import Variable, floor
from pydrake.symbolic import min as symbolic_min
from pydrake.systems.primitives import (
    AffineSystem,
    BarycentricMeshSystem,
    LinearSystem,
    LinearTransformDensity,
    SymbolicVectorSystem,
)

from ..dmp.dynamics import affine_coefficients, forcing
from ..dmp.phase import phase
from ..dmp.translation import forcing_at
from .canonical import stopped_tau
from .common import STEP_FRACTIONS

#: Knots of a forcing table past the duration: geometric in time, out to this many durations
#: (C++ lookups slow down with the knot count: the table has one knot per step only where the
#: samples are).
TAIL_KNOTS, TAIL_SPAN = 40, 6.0
#: Where :func:`canonical_stopping`'s output holds the table inputs of the step's middle and end.
STOPPED_TABLE_INPUTS = (1, 3)
#: Knots per step of the table of the stopped phase (:func:`phase_table`): its linear
#: interpolation between them is the only error phase stopping adds to the exact step.
KNOTS_PER_STEP = 2


def _expm(m: np.ndarray) -> np.ndarray:
    from scipy.linalg import expm  # scipy.linalg only when an exact Diagram is built

    return expm(m)


@functools.lru_cache(maxsize=64)
def step_matrices(tau: float, alpha_y_dot: float, alpha_y: float, dt: float):
    """``(Ad, Bg, (B0, Bm, B1), Bc)`` (2x2, 2x1 each, read-only) of the exact step of one axis:
    goal and coupling acceleration held constant, forcing the parabola through ``F_k``,
    ``F_{k+1/2}``, ``F_{k+1}``.  Cached: the Diagrams of one model and step repeat them."""
    k, d, u = affine_coefficients(tau, alpha_y_dot, alpha_y)
    # augmented state (y, v, g, F, r, w, c): dF/dt = r, dr/dt = w; w, g and c constant over the step
    m = np.zeros((7, 7))
    m[0, 1] = 1.0
    m[1, :4] = (-k, -d, k, u)
    m[1, 6] = 1.0
    m[3, 4] = m[4, 5] = 1.0
    e = _expm(m * dt)[:2]
    ad, bg, bf, br, bw, bc = e[:, :2], e[:, 2:3], e[:, 3:4], e[:, 4:5], e[:, 5:6], e[:, 6:7]
    # F(s) = F_k + r s + w s^2 / 2 through the three values: r, w linear in (F_k, F_{k+1/2}, F_{k+1})
    r = np.array([-3.0, 4.0, -1.0]) / dt
    w = np.array([4.0, -8.0, 4.0]) / dt**2
    out = (ad, bg, *(bf * (i == 0) + br * r[i] + bw * w[i] for i in range(3)), bc)
    for m in out:
        m.setflags(write=False)
    return out[0], out[1], out[2:5], out[5]


def _per_axis(m: np.ndarray, dim: int) -> np.ndarray:
    """One axis' matrix ``m`` for ``dim`` independent axes: ``kron(m, I)`` (numpy's ``kron`` costs
    ~10x this at these sizes)."""
    rows, cols = m.shape
    return (m[:, None, :, None] * np.eye(dim)[None, :, None, :]).reshape(rows * dim, cols * dim)


def transformation_matrices(start_size: int, goal, tau: float, alpha_y_dot: float, alpha_y: float, dt: float,
                            goal_input: bool, coupling_input: bool = False):
    """``(A, B, f0)`` of :func:`transformation_affine`: ``z_{k+1} = A z_k + B u_k + f0`` for ``D =
    start_size`` axes, ``u`` the forcing across the step, then the goal and the coupling as asked."""
    ad, bg, bf, bc = step_matrices(tau, alpha_y_dot, alpha_y, dt)
    goal = np.asarray(goal, dtype=float)
    a = _per_axis(ad, start_size)
    b = _per_axis(np.hstack(list(bf) + ([bg] if goal_input else []) + ([bc] if coupling_input else [])), start_size)
    f0 = np.zeros(2 * start_size) if goal_input else _per_axis(bg, start_size) @ goal
    return a, b, f0


def transformation_affine(start, start_velocity, goal, tau: float, alpha_y_dot: float, alpha_y: float,
                          dt: float, goal_input: bool, coupling_input: bool = False, held_start=None,
                          scaled: bool = False) -> AffineSystem:
    """The exact-step transformation system of ``D`` axes as a discrete ``AffineSystem``.

    State ``(y, v)`` (2D, starting at ``(start, start_velocity)``) and output the state (no direct
    feedthrough).  Input ``(y, v, F_k, F_{k+1/2}, F_{k+1})``: its own state (which it ignores) and
    the forcing at :data:`STEP_FRACTIONS` of the step, followed, with ``goal_input``, by the goal
    (D; else ``goal`` is a constant) and, with ``coupling_input``, by the coupling acceleration
    (D [m/s^2], held over the step).  That input is also the acceleration's
    (:func:`acceleration_affine`): one multiplexer (or :func:`goal_forcing`) stacks it for both.

    With ``held_start`` (D: the forcing at the phase 1) the state is ``(y, v, F_k)``: the step's
    start forcing kept from the previous step's end, which the input passes back.  With ``scaled``
    the kept forcing is the unscaled one (``held_start`` unscaled) and the input, the output of
    :func:`goal_forcing` with ``held=True``, ends with the unscaled ``f_{k+1}``.
    """
    dim = len(start)
    a, b, f0 = transformation_matrices(dim, goal, tau, alpha_y_dot, alpha_y, dt, goal_input, coupling_input)
    state = np.concatenate([start, start_velocity])
    b = np.hstack([np.zeros((2 * dim, 2 * dim)), b, np.zeros((2 * dim, dim if scaled else 0))])
    if held_start is not None:  # the next F_k: this step's end (unscaled: the input's last entries)
        end = b.shape[1] - dim if scaled else 4 * dim
        a = np.block([[a, np.zeros((2 * dim, dim))], [np.zeros((dim, 3 * dim))]])
        b = np.vstack([b, np.eye(dim, b.shape[1], end)])
        f0 = np.concatenate([f0, np.zeros(dim)])
        state = np.concatenate([state, held_start])
    size = state.size
    system = AffineSystem(a, b, f0, np.eye(size), np.zeros((size, b.shape[1])), np.zeros(size), dt)
    system.configure_default_state(state)
    return system


def acceleration_matrices(goal, tau: float, alpha_y_dot: float, alpha_y: float, goal_input: bool,
                          coupling_input: bool = False, ignored: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``(D_a, a0)`` of :func:`acceleration_affine`: ``a = D_a (y, v, u) + a0`` (2.3 + the coupling);
    ``ignored``: entries after ``u`` that ``a`` does not depend on."""
    goal = np.asarray(goal, dtype=float)
    dim = goal.size
    eye = np.eye(dim)
    k, d, u = affine_coefficients(tau, alpha_y_dot, alpha_y)
    blocks = [-k * eye, -d * eye, u * eye, 0 * eye, 0 * eye]
    blocks += ([k * eye] if goal_input else []) + ([eye] if coupling_input else []) + [np.zeros((dim, ignored))]
    return np.hstack(blocks), (np.zeros(dim) if goal_input else k * goal)


def acceleration_affine(goal, tau: float, alpha_y_dot: float, alpha_y: float, goal_input: bool,
                        coupling_input: bool = False, ignored: int = 0) -> AffineSystem:
    """The acceleration 2.3 (+ the coupling) at the step's start, a stateless ``AffineSystem``.

    Input that of :func:`transformation_affine`: ``(y, v)`` (2D), the forcing across the step, then
    the goal and the coupling acceleration as it has them, then ``ignored`` entries; output ``a``
    (D) at ``y, v``, the goal and ``F_k``.
    """
    dd, y0 = acceleration_matrices(goal, tau, alpha_y_dot, alpha_y, goal_input, coupling_input, ignored)
    return AffineSystem(np.zeros((0, 0)), np.zeros((0, dd.shape[1])), np.zeros(0), np.zeros((y0.size, 0)), dd, y0, 0.0)


def step_phases(tau: float, alpha_x: float, dt: float) -> np.ndarray:
    """``(3,)``: the unstopped phase ratio ``x(t_k + s) / x_k`` at :data:`STEP_FRACTIONS` of a step (2.5)."""
    return phase(dt * np.asarray(STEP_FRACTIONS), tau, alpha_x)


def canonical_linear(tau: float, alpha_x: float, dt: float, across_step: bool = False) -> LinearSystem:
    """The canonical system without phase stopping, stepped exactly: state ``x`` (from 1), output
    the phase ``x`` followed, with ``across_step``, by the phases across the step
    ``(x_k, x_{k+1/2}, x_{k+1})``."""
    ratios = step_phases(tau, alpha_x, dt)
    c = np.concatenate([[1.0], ratios if across_step else []])[:, None]
    system = LinearSystem(ratios[-1:, None], np.zeros((1, 0)), c, np.zeros((c.size, 0)), dt)
    system.configure_default_state(np.ones(1))
    return system


#: The tail's knot times over the duration (:func:`_tail`), a constant: ``np.geomspace`` costs ~30 us a call.
_TAIL_RATIOS = np.geomspace(1.0, TAIL_SPAN, TAIL_KNOTS + 1)[1:]
_TAIL_RATIOS.setflags(write=False)


def _tail(duration: float, last: float) -> np.ndarray:
    """The tables' knot times past the steps' (``last``): geometric out to ``TAIL_SPAN`` durations."""
    tail = duration * _TAIL_RATIOS
    return tail[tail > last]


def step_forcing(dmp, scaling, tau: float, dt: float, steps, later=()) -> np.ndarray:
    """``(K, 3D)``: the forcing ``(F_k, F_{k+1/2}, F_{k+1})`` at :data:`STEP_FRACTIONS` of the unstopped
    steps starting at ``k dt`` for ``k < steps`` (an int), or at the given start times (an array),
    then of the steps starting at the times ``later``; :func:`drake_dmp.dmp.translation.forcing_at`,
    one vectorised call on a monotone grid (all steps at once: each call costs its own set-up)."""
    fractions = dt * np.asarray(STEP_FRACTIONS)
    later = (np.asarray(later, dtype=float)[:, None] + fractions).reshape(-1)
    if np.ndim(steps) == 0:  # consecutive steps share their ends: 2K + 1 phases
        shared = 2 * int(steps) + 1
        f = forcing_at(dmp, np.concatenate([np.arange(shared) * (dt / 2), later]), tau, scaling)
        rows = np.hstack([f[0:shared - 1:2], f[1:shared:2], f[2:shared:2]])
        return np.vstack([rows, f[shared:].reshape(-1, rows.shape[1])])
    times = np.concatenate([(np.asarray(steps, dtype=float)[:, None] + fractions).reshape(-1), later])
    f = forcing_at(dmp, times, tau, scaling)
    return f.reshape(-1, len(STEP_FRACTIONS) * f.shape[-1])


def forcing_table(dmp, scaling, tau: float, duration: float, dt: float) -> BarycentricMeshSystem:
    """Input ``x_k``; output the forcing ``(F_k, F_{k+1/2}, F_{k+1})`` (3D) of the step starting at
    phase ``x_k``, tabulated at the phases of the unstopped steps up to ``duration`` (exact there),
    at :data:`TAIL_KNOTS` later times and at ``x = 0``.  ``scaling``: the part's ``(S, b)``; the
    values are :func:`drake_dmp.dmp.dynamics.forcing`."""
    count = int(np.ceil(duration / dt)) + 2
    tail = _tail(duration, count * dt)
    rows = step_forcing(dmp, scaling, tau, dt, count, tail)
    # the mesh's points ascend: x = 0 (no forcing), then the steps' phases from the last to 1
    values = np.vstack([np.zeros(rows.shape[1]), rows[::-1]])
    knots = np.append(phase(np.concatenate([np.arange(count) * dt, tail]), tau, dmp.gains.alpha_x), 0.0)
    return BarycentricMeshSystem(BarycentricMesh([set(knots.tolist())]), np.asfortranarray(values.T))


def table_shape(duration: float, dt: float) -> tuple[int, int, int]:
    """``(knots, c1, c2)`` of a stopped-phase table (:func:`phase_table`): the knots' count and the
    two coprime periods (``c1 = c2 + 1``, ``c1 c2 >= knots``) its knot index is read modulo."""
    knots = int(np.ceil(TAIL_SPAN * duration * KNOTS_PER_STEP / dt)) + 1
    c2 = int(np.ceil(np.sqrt(knots)))
    return knots, c2 + 1, c2


def phase_table(dmp, scaling, tau: float, duration: float, dt: float, size: int = 2, reads=(0,)) -> list:
    """C++ tables of the forcing ``F`` (D) at the phase of the equivalent time ``u h`` (``h = dt /``
    :data:`KNOTS_PER_STEP`), input ``(u mod c1, u mod c2)`` (:func:`table_shape`), linear in ``u``
    between the knots ``u = 0, 1, ...``: the lookup of :func:`canonical_stopping`'s stopped phase.

    A point ``(j mod c1 + w, j mod c2 + w)`` lies on the diagonal of a mesh cell, which the mesh's
    triangulation keeps: its value is ``(1 - w) F_j + w F_{j+1}``.  Two coordinates of ``~sqrt(K)``
    knots each, not one of ``K``: a ``BarycentricMesh`` finds a coordinate's cell in time linear in
    the knots below it.  The knots are the unstopped phases of every ``h``: exact at the step's
    start, middle and end while the phase is not stopped.  Up to the steps of ``duration`` the
    values are :func:`drake_dmp.dmp.dynamics.forcing` (``scaling``: the part's ``(S, b)``); after
    them, out to :data:`TAIL_SPAN` durations, its values at :data:`TAIL_KNOTS` geometric times,
    interpolated linearly in the phase (as the table of :func:`forcing_table` is there).

    One table per entry of ``reads``, each with an input of ``size`` entries and reading the
    coordinates at ``read, read + 1`` (:data:`STOPPED_TABLE_INPUTS` of :func:`canonical_stopping`'s
    output): the other entries are mesh dimensions of a single knot, which the interpolation
    ignores, so the tables take the canonical system's output without a demultiplexer.
    """
    knots, c1, c2 = table_shape(duration, dt)
    alpha_x = dmp.gains.alpha_x
    times = np.arange(knots) * (dt / KNOTS_PER_STEP)
    exact_knots = KNOTS_PER_STEP * (int(np.ceil(duration / dt)) + 2) + 1
    later = phase(np.concatenate([times[exact_knots - 1:exact_knots], _tail(duration, times[exact_knots - 1])]),
                  tau, alpha_x)[::-1]  # ascending phases
    rows = forcing(np.concatenate([phase(times[:exact_knots - 1], tau, alpha_x), later[::-1]]), dmp.weights,
                   dmp.basis.centers, dmp.basis.widths, *scaling)
    tail = rows[exact_knots - 1:][::-1]
    x = phase(times[exact_knots:], tau, alpha_x)
    values = np.vstack([rows[:exact_knots], np.column_stack(
        [np.interp(x, later, tail[:, j]) for j in range(rows.shape[1])])])
    # the mesh point (p, q), p fastest, holds the knot j with j = p (mod c1) and j = q (mod c2):
    # j = p + c1 ((q - p) mod c2), as c1 = 1 (mod c2) (p, q taken mod c1, c2)
    p = np.arange(c1 + 1) % c1
    q = np.arange(c2 + 1)[:, None] % c2
    at = np.minimum(p + c1 * ((q - p) % c2), knots - 1).reshape(-1)
    values = np.take(values, at, axis=0).T  # Fortran order, as the mesh's Eigen matrix (take: ~4x indexing)
    tables = []
    for read in reads:
        grid = [{0.0}] * size
        grid[read:read + 2] = [set(np.arange(c1 + 1.0).tolist()), set(np.arange(c2 + 1.0).tolist())]
        tables.append(BarycentricMeshSystem(BarycentricMesh(grid), values))
    return tables


def canonical_stopping(tau: float, alpha_x: float, alpha_e: float, coupling_size: int, dt: float, duration: float,
                       phases: bool = False):
    """The canonical system with phase stopping, stepped exactly in C++: ``(rates, canonical)``.

    The phase is kept as its equivalent time ``t`` (``x = exp(-alpha_x t / tau)``, 2.5) counted in
    knots of :func:`phase_table`: ``u = t / h``, ``h = dt /`` :data:`KNOTS_PER_STEP`.  Over ``s``
    seconds the stopped phase ``x exp(-alpha_x s / tau')`` advances ``t`` by ``s tau / tau'``
    (``tau' =`` :func:`.canonical.stopped_tau`, the Python ``CanonicalSystem``'s formula on
    symbolic variables).  ``rates`` (stateless) maps the tracking error ``e`` (held over the step)
    to the advances of ``u`` at the step's middle and end; Drake caches them while ``e`` does not
    change.  ``canonical`` has state ``u`` (0: the phase 1), input the advances, and output the
    phase ``x_k``, then for the step's middle and end the table input ``(u mod c1, u mod c2)`` of
    ``u`` clamped to the last knot (:func:`table_shape`), then, with ``phases``, ``(x_{k+1/2},
    x_{k+1})``.
    """
    knots, c1, c2 = table_shape(duration, dt)
    e = np.array([Variable(f"e{i}") for i in range(int(coupling_size))])
    h = dt / KNOTS_PER_STEP
    with _symbolic():
        advances = dt / h * np.asarray(STEP_FRACTIONS[1:]) * (tau / stopped_tau(tau, alpha_e, e))
        rates = SymbolicVectorSystem(input=e, output=advances)
        u = Variable("u")
        advance = [Variable("advance_middle"), Variable("advance_end")]
        out = [u]
        for step in advance:
            knot = symbolic_min(u + step, knots - 1.0)
            out += [knot - c1 * floor(knot / c1), knot - c2 * floor(knot / c2)]
        out += [u + step for step in advance] if phases else []
        out = np.array(out, dtype=object)
        at = np.array([0] + list(range(5, out.size)))
        out[at] = phase(h * out[at], tau, alpha_x)
        canonical = SymbolicVectorSystem(state=[u], input=advance, dynamics=[u + advance[-1]], output=out,
                                         time_period=dt)
    return rates, canonical


def affine_scaling(scaling, goal) -> tuple[np.ndarray, np.ndarray] | None:
    """``(S_g, b_g)``, each ``(D + 1, ...)``, with ``S(g) = S_g[0] + sum_j g_j S_g[1 + j]`` (same for
    ``b``) when ``scaling`` (``goal -> (S, b)``) is affine in the goal (the ``per_axis`` and
    ``goal_shift`` scalings), found by probing it at 0 and the unit goals; ``None`` when it is not
    (``rotodilation``: checked at ``2 goal + 1``)."""
    goal = np.asarray(goal, dtype=float)
    dim = goal.size
    probes = [scaling(p) for p in np.vstack([np.zeros(dim), np.eye(dim)])]
    s = np.array([np.asarray(p[0], dtype=float) for p in probes])
    b = np.array([np.asarray(p[1], dtype=float) for p in probes])
    s[1:] -= s[0]
    b[1:] -= b[0]
    check = 2.0 * goal + 1.0
    s_check, b_check = scaling(check)
    if not (_close(s[0] + (check @ s[1:].reshape(dim, -1)).reshape(s[0].shape), s_check)
            and _close(b[0] + check @ b[1:], b_check)):
        return None
    return s, b


def _close(a: np.ndarray, b, tol: float = 1e-12) -> bool:
    """``np.allclose(a, b, rtol=tol, atol=tol)`` (equal infinities close, NaN never), without its
    ~25 us of dispatch a call."""
    b = np.asarray(b, dtype=float)
    with np.errstate(invalid="ignore"):
        return bool(np.all((a == b) | (np.isfinite(b) & (np.abs(a - b) <= tol + tol * np.abs(b)))))


def goal_forcing(terms: tuple[np.ndarray, np.ndarray], dim: int, coupling: bool = False, held: bool = False):
    """The forcing across the step for a goal input, in C++: ``(matrix, product)``.

    ``product`` (a ``LinearTransformDensity``, used for its product ``w_out = A w_in`` only) takes
    ``w_in``: the transformation system's state ``(y, v)``, the unscaled forcing ``f_i = x_i
    phi(x_i)`` at the step's three phases (3D), the phases (3; only when ``b`` is not zero,
    :func:`offsets`), the goal ``g`` (D) and, with ``coupling``, the coupling acceleration ``c``
    (D).  It outputs ``(y, v)``, ``F_i = S(g) f_i + x_i b(g)`` (3D, 2.4 with the affine ``(S, b)``
    of :func:`affine_scaling`), ``g`` (and ``c``): the input of :func:`transformation_affine` and
    of the acceleration.  ``matrix`` (a stateless ``AffineSystem``, input ``g``) gives ``A(g)``,
    column-major; Drake caches it while the goal does not change.

    With ``held`` the state is that of :func:`transformation_affine` with ``scaled=True``,
    ``(y, v, f_k)``, followed by ``f_{k+1/2}, f_{k+1}``; ``w_out`` ends with ``f_{k+1}``.
    """
    s_g, b_g = (np.asarray(t, dtype=float) for t in terms)
    phases = 3 if offsets(terms) else 0
    passed = dim * (2 if coupling else 1)
    f_cols = 2 * dim + dim * np.arange(3)  # the first column of each f_i in w_in
    p_col = 5 * dim + phases               # the first of the passed (g, c)
    rows, cols = 5 * dim + passed + (dim if held else 0), p_col + passed
    blocks = np.zeros((dim + 1, rows, cols))  # A(g) = blocks[0] + sum_j g_j blocks[1 + j]
    blocks[0, :2 * dim, :2 * dim] = np.eye(2 * dim)
    for i in range(3):
        r = 2 * dim + i * dim
        blocks[:, r:r + dim, f_cols[i]:f_cols[i] + dim] = s_g
        if phases:
            blocks[:, r:r + dim, 5 * dim + i] = b_g
    blocks[0, 5 * dim:5 * dim + passed, p_col:] = np.eye(passed)
    if held:
        blocks[0, rows - dim:, f_cols[2]:f_cols[2] + dim] = np.eye(dim)
    vectors = blocks.transpose(0, 2, 1).reshape(dim + 1, -1)  # column-major A(g)
    matrix = AffineSystem(np.zeros((0, 0)), np.zeros((0, dim)), np.zeros(0), np.zeros((rows * cols, 0)),
                          vectors[1:].T, vectors[0], 0.0)
    product = LinearTransformDensity(RandomDistribution.kGaussian, cols, rows)
    return matrix, product


def offsets(terms: tuple[np.ndarray, np.ndarray]) -> bool:
    """Whether the affine scaling ``terms`` (:func:`affine_scaling`) has an offset ``b(g)``, whose
    forcing term ``x b(g)`` needs the phases (``goal_shift``; ``per_axis`` has none)."""
    return bool(np.any(np.asarray(terms[1]) != 0.0))


def _symbolic():
    """numpy's arithmetic on arrays of symbolic expressions, without the floating-point flags the
    object loops leave behind (they are not the expressions' values)."""
    return np.errstate(invalid="ignore", divide="ignore")
