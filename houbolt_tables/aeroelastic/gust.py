"""Gust forces and the response to sinusoidal, discrete (1 - cos) and continuous gusts.

A vertical gust of upwash ``w_g`` (positive up) travelling with the flow,

    w_g(x, t) / U = exp(i omega (t - (x - x_ref) / U)),

meets the point ``x = x_ref`` at phase zero. It enters the boundary condition like an
angle of attack ``w_g/U`` (eq 71): its column of ``w/U`` at the downwash points is

    g = -exp(-i 2 k (x_dw - x_ref) / ref_chord),        k = omega ref_chord / (2 U),

and its pressure ``dCp_g = A^-1 g`` (eq 80's second term) does the work
``Q_g,i = sum_boxes Z_i(load point) dCp_g area`` (per unit dynamic pressure, on the grid's
own boxes, as :func:`houbolt_tables.generalized_aero_forces`). A gust uniform in span is
symmetric: on a half grid it uses the symmetric matrix, and antisymmetric modes are
refused (it does no work on them).

With a :class:`~houbolt_tables.StructuralModel` the generalized coordinates ``xi`` per
unit gust velocity solve (eqs 78-81, in generalized coordinates)

    (-omega^2 M + i omega B + K_g - q Q(k)) xi = q Q_g(k) / U,       q = rho U^2 / 2,

or, by the report's inversion-free route (eqs 82-84), the box loads directly from

    [ A          -D ] [dCp]   [g / U]
    [ -q W^T      E ] [ xi] = [  0  ],    E = -omega^2 M + i omega B + K_g,

with ``D`` the modes' downwash ``w/U`` (eq 24b) and ``W = Z(load points) area``:
eliminating ``xi`` gives eq 83's ``H dCp = g / U``, ``H = A - q D E^-1 W^T``. Both routes
give the same numbers (to round-off). Discrete gusts follow by FFT of the gust's time
history times the frequency response, continuous turbulence by integrating the von
Karman spectrum against it.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from houbolt_tables import _validate
from houbolt_tables._threads import blas_threads
from houbolt_tables.aero import sweep
from houbolt_tables.aero.modes import Modes
from houbolt_tables.aero.normalwash import MatrixAssembly, normalwash_matrix
from houbolt_tables.aeroelastic.aeroforces import modelled_work
from houbolt_tables.aeroelastic.structure import StructuralModel
from houbolt_tables.lookup.strip.table import KernelTable
from houbolt_tables.surfaces.grid import BoxGrid
from houbolt_tables.surfaces.symmetry import Symmetry

__all__ = [
    "GustResponse",
    "GustTimeHistory",
    "TurbulenceResponse",
    "gust_forces",
    "gust_frequency_limit",
    "gust_response",
    "gust_time_history",
    "one_minus_cosine",
    "von_karman",
    "von_karman_psd",
]

FORMULATIONS = ("modal", "direct")

#: The von Karman constant a of ``1 + (a L omega / V)^2`` (CS-25.341, Nastran).
VON_KARMAN_A = 1.339

#: Fraction of the window ahead of the gust's arrival in a time history: the response
#: there must be zero (causality), so it shows whether the window was long enough.
_LEAD = 0.1

#: Relative size of the response left at the window's end (and ahead of the gust) above
#: which a time history warns that the response had not decayed.
_DECAY_TOLERANCE = 1e-3


# --------------------------------------------------------------------------- forces


def gust_forces(
    modes: Modes,
    table: KernelTable,
    *,
    mach: float,
    k: float | Sequence[float],
    ref_chord: float,
    x_ref: float = 0.0,
) -> NDArray[np.complex128]:
    """Generalized forces of the sinusoidal gust of unit angle ``w_g/U = 1`` (eq 71).

    Parameters
    ----------
    modes : Modes
        m modes on the grid (symmetric or, on a grid without a symmetry plane, any).
    table : KernelTable
        From :func:`houbolt_tables.load_table`.
    mach : float
        Mach number, 0 <= M < 1.
    k : float or 1-D sequence
        Reduced frequency(ies) ``omega ref_chord / (2 U)``, >= 0.
    ref_chord : float
        Reference chord of ``k``, in the grid's length unit.
    x_ref : float
        Where the gust has phase zero (module docstring), in the grid's length unit.

    Returns
    -------
    ndarray of complex
        ``Q_g`` (m,) for scalar ``k``, (len(k), m) for a sequence: per unit dynamic
        pressure and unit gust angle, on the grid's own boxes (the modelled half of a
        half grid). For a heave mode ``Z = 1`` it is ``sum dCp area``, the lift over q.

    Raises
    ------
    ValueError
        For antisymmetric modes, invalid arguments, or a ``k`` outside the table.
    """
    grid = _gust_grid(modes)
    mach = _mach(mach)
    ks = _validate.frequencies(_sequence("k", k), name="k")
    ref_chord = _validate.positive("ref_chord", ref_chord)
    x_ref = _finite("x_ref", x_ref)
    out = np.empty((len(ks), modes.count), dtype=complex)
    assembly = MatrixAssembly(grid, table, mach=mach, k=ks, ref_chord=ref_chord)
    with sweep.threads(grid.size, "auto"):
        columns = sweep.solve_sweep(
            assembly, mach, ks, lambda kk: gust_column(grid, kk, ref_chord, x_ref)[:, None]
        )
        for where, dcp in columns:
            out[where] = modelled_work(modes, dcp)[:, 0]
    return out[0] if np.ndim(k) == 0 else out


def gust_column(grid: BoxGrid, k: float, ref_chord: float, x_ref: float) -> NDArray[np.complex128]:
    """``w/U`` of the unit gust angle at the downwash points (eq 71), shape (N,): the
    vertical gust's component along each box's normal (none on a fin)."""
    x = grid.downwash_points[:, 0]
    return -grid.normals[:, 2] * np.exp(-2j * k * (x - x_ref) / ref_chord)


def gust_frequency_limit(
    grid: BoxGrid, table: KernelTable, *, mach: float, velocity: float
) -> float:
    """The highest circular frequency (rad/s) the table allows on ``grid`` at ``velocity``.

    3-D: the strip reduced frequency ``kappa = 2 k lambda / ref_chord = omega lambda / U``
    up to ``table.domain['kappa'][1]``. 2-D: unlimited at M = 0 (closed form), else
    ``(omega / U) max |x_dw - x_load|`` up to the 2-D table's ``q`` bound (no reference
    chord: it enters through ``k`` and cancels).
    """
    velocity = _validate.positive("velocity", velocity)
    mach = _mach(mach)
    if grid.two_dimensional and mach > 0.0 and table.airfoil is None:
        raise ValueError(
            "an airfoil grid at M > 0 needs a 2-D (Possio) table paired with the table: "
            "load_table(path, airfoil=houbolt_tables.load_airfoil_table())"
        )
    # omega = 2 k U / ref_chord: with ref_chord 2, omega = k U.
    return float(table.reach(grid, ref_chord=2.0, mach=mach).k_max * velocity)


# --------------------------------------------------------------------------- response


@dataclass(frozen=True, eq=False)
class GustResponse:
    """Frequency response to a sinusoidal gust, per unit gust velocity ``w_g`` (m/s).

    Attributes
    ----------
    frequencies : ndarray (nf,)
        Circular frequencies omega, rad/s.
    reduced_frequencies : ndarray (nf,)
        ``k = omega ref_chord / (2 U)``.
    coordinates : ndarray (nf, m) complex
        Generalized coordinates per unit ``w_g``: coordinate unit per (m/s), or per the
        velocity unit in use.
    generalized_forces : ndarray (nf, m) complex
        Total aerodynamic generalized force ``q (Q xi + Q_g / U)`` per unit ``w_g``, on
        the grid's own boxes.
    pressures : ndarray (nf, N) complex
        Lifting pressure coefficient dCp of each box per unit ``w_g`` (gust and motion).
    lift_coefficient : ndarray (nf,) complex
        CL per unit ``w_g`` as :func:`houbolt_tables.lift_coefficient` (the whole wing,
        on its whole area, also for a half grid; per unit span on its chord in 2-D).
    lift : ndarray (nf,) complex
        Lift force per unit ``w_g``: of the whole wing (both halves of a half grid);
        per unit span in 2-D.
    names : tuple of str
        The coordinates' names.
    mach, density, velocity, ref_chord, x_ref : float
        The flight condition and the gust's reference point.
    formulation : str
        ``"modal"`` or ``"direct"``.
    """

    frequencies: NDArray[np.float64]
    reduced_frequencies: NDArray[np.float64]
    coordinates: NDArray[np.complex128]
    generalized_forces: NDArray[np.complex128]
    pressures: NDArray[np.complex128]
    lift_coefficient: NDArray[np.complex128]
    lift: NDArray[np.complex128]
    names: tuple[str, ...]
    mach: float
    density: float
    velocity: float
    ref_chord: float
    x_ref: float
    formulation: str

    def __post_init__(self) -> None:
        for name in (
            "frequencies",
            "reduced_frequencies",
            "coordinates",
            "generalized_forces",
            "pressures",
            "lift_coefficient",
            "lift",
        ):
            value = np.array(getattr(self, name))
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "names", tuple(self.names))

    def __repr__(self) -> str:
        w = self.frequencies
        return (
            f"GustResponse({len(w)} frequencies {w.min():.4g}-{w.max():.4g} rad/s, "
            f"coordinates {self.names}, U = {self.velocity:g}, {self.formulation})"
        )


def gust_response(
    model: StructuralModel,
    table: KernelTable,
    *,
    mach: float,
    density: float,
    velocity: float,
    ref_chord: float,
    frequencies: ArrayLike,
    x_ref: float = 0.0,
    formulation: str = "modal",
) -> GustResponse:
    """Frequency response of ``model`` to a sinusoidal vertical gust (Section VIII).

    Parameters
    ----------
    model : StructuralModel
        Generalized mass, stiffness, damping and the modes on the aero grid (a half
        model on a half grid: Q and Q_g are the modelled half's, as the structure).
    table : KernelTable
        From :func:`houbolt_tables.load_table`.
    mach : float
        Mach number, 0 <= M < 1.
    density, velocity : float
        Air density and flight speed U, > 0, in units consistent with the model's.
    ref_chord : float
        Reference chord of the reduced frequency, in the grid's length unit.
    frequencies : array_like (nf,)
        Circular frequencies omega >= 0, rad/s (per the model's time unit). At most
        :func:`gust_frequency_limit`.
    x_ref : float
        Where the gust has phase zero (module docstring).
    formulation : {"modal", "direct"}
        ``"modal"``: Q(k) and Q_g(k) from one matrix and one LU per frequency, then the
        m x m equations of eq 81. ``"direct"``: eqs 82-84, the box loads and coordinates
        from one (N + m) block system per frequency, without inverting the matrix A.

    Returns
    -------
    GustResponse
        Per unit gust velocity ``w_g``.

    Raises
    ------
    ValueError
        For invalid arguments, frequencies beyond the table (the message gives the
        highest allowed) or a singular system (a rigid-body coordinate at omega = 0).

    Notes
    -----
    Each frequency is computed exactly (no interpolation in k): one matrix assembly,
    of a few milliseconds for a hundred boxes, per frequency.
    """
    from scipy.linalg import LinAlgError, solve

    if not isinstance(model, StructuralModel):
        raise ValueError(f"model must be houbolt_tables.StructuralModel, got {type(model)!r}")
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    modes = model.modes
    grid = _gust_grid(modes)
    mach = _mach(mach)
    density = _validate.positive("density", density)
    velocity = _validate.positive("velocity", velocity)
    ref_chord = _validate.positive("ref_chord", ref_chord)
    x_ref = _finite("x_ref", x_ref)
    omegas = _validate.frequencies(_sequence("frequencies", frequencies), name="frequencies")
    limit = gust_frequency_limit(grid, table, mach=mach, velocity=velocity)
    if omegas.max() > limit * (1.0 + 1e-12):
        raise ValueError(
            f"frequencies reach {omegas.max():.6g} rad/s, beyond the table on this grid: "
            f"the highest frequency allowed at U = {velocity:g} is {limit:.6g} rad/s (strip "
            "reduced frequency omega lambda / U at the table's bound); use lower "
            "frequencies, narrower strips or a larger table"
        )
    q = 0.5 * density * velocity**2
    m, n = modes.count, grid.size
    mass, damping, stiffness = model.mass, model.viscous_damping, model.complex_stiffness
    weights = modes.load_z * grid.areas[:, None]
    ks = omegas * ref_chord / (2.0 * velocity)
    xi = np.empty((len(omegas), m), dtype=complex)
    dcp = np.empty((len(omegas), n), dtype=complex)

    def structure(i: int) -> NDArray[np.complex128]:
        omega = omegas[i]
        return -(omega**2) * mass + 1j * omega * damping + stiffness

    def gust(kk: float) -> NDArray[np.complex128]:
        return gust_column(grid, kk, ref_chord, x_ref) / velocity

    singular_at = 0
    with blas_threads(n + m):
        try:
            if formulation == "modal":
                # The pressures of each mode and of the gust first, by the sweep's solver;
                # then the m x m modal equations at each frequency.
                assembly = MatrixAssembly(grid, table, mach=mach, k=ks, ref_chord=ref_chord)
                solutions = sweep.solve_sweep(
                    assembly, mach, ks,
                    lambda kk: np.column_stack([modes.downwash(kk, ref_chord), gust(kk)]),
                )  # fmt: skip
                for where, columns in solutions:
                    work = weights.T @ columns
                    for i in where:
                        singular_at = i
                        xi[i] = solve(structure(i) - q * work[:, :m], q * work[:, m])
                        dcp[i] = columns[:, :m] @ xi[i] + columns[:, m]
            else:
                for i, kk in enumerate(ks):
                    singular_at = i
                    matrix = normalwash_matrix(grid, table, mach=mach, k=kk, ref_chord=ref_chord)
                    downwash = modes.downwash(kk, ref_chord)
                    block = np.block([[matrix, -downwash], [-q * weights.T, structure(i)]])
                    rhs = np.concatenate([gust(kk), np.zeros(m)])
                    both = solve(block, rhs, overwrite_a=True, check_finite=False)
                    dcp[i], xi[i] = both[:n], both[n:]
        except LinAlgError as err:
            raise ValueError(
                f"the gust equations are singular at omega = {omegas[singular_at]:g} rad/s "
                f"({err}): a coordinate without stiffness (a rigid-body mode) has no static "
                "response; leave out omega = 0 or give it a (soft) stiffness"
            ) from None
    whole = 2.0 if grid.symmetric else 1.0
    lift = whole * q * (dcp @ grid.areas)
    return GustResponse(
        frequencies=omegas,
        reduced_frequencies=ks,
        coordinates=xi,
        generalized_forces=q * dcp @ weights,
        pressures=dcp,
        lift_coefficient=lift / (q * whole * grid.areas.sum()),
        lift=lift,
        names=modes.names,
        mach=mach,
        density=density,
        velocity=velocity,
        ref_chord=ref_chord,
        x_ref=x_ref,
        formulation=formulation,
    )


# --------------------------------------------------------------------------- 1 - cos


@dataclass(frozen=True, eq=False)
class GustTimeHistory:
    """Response to a discrete ``1 - cos`` gust.

    Attributes
    ----------
    time : ndarray (n,)
        Seconds (the model's time unit); the gust meets ``x_ref`` at ``t = 0``, and the
        first tenth of the window is ahead of it.
    gust_velocity : ndarray (n,)
        ``w_g(t)`` at ``x_ref``.
    coordinates : ndarray (n, m)
        The generalized coordinates.
    lift : ndarray (n,)
        Lift of the whole wing (per unit span in 2-D), as :attr:`GustResponse.lift`.
    names : tuple of str
    gust_length, amplitude, velocity : float
    """

    time: NDArray[np.float64]
    gust_velocity: NDArray[np.float64]
    coordinates: NDArray[np.float64]
    lift: NDArray[np.float64]
    names: tuple[str, ...]
    gust_length: float
    amplitude: float
    velocity: float

    def __post_init__(self) -> None:
        for name in ("time", "gust_velocity", "coordinates", "lift"):
            value = np.array(getattr(self, name))
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "names", tuple(self.names))

    def peaks(self) -> dict[str, float]:
        """Largest absolute value of each coordinate and of the lift."""
        peaks = np.abs(self.coordinates).max(axis=0)
        return {
            **dict(zip(self.names, peaks.tolist(), strict=True)),
            "lift": float(np.abs(self.lift).max()),
        }


def one_minus_cosine(
    response: GustResponse,
    *,
    gust_length: float,
    amplitude: float,
    samples: int | None = None,
) -> GustTimeHistory:
    """Time history of the response to ``w_g = amplitude/2 (1 - cos(2 pi U t / gust_length))``.

    The gust lasts ``0 <= U t <= gust_length`` at ``x_ref``; its penetration along the
    wing is in the frequency response (the phase of eq 71).

    Parameters
    ----------
    response : GustResponse
        On an FFT grid ``omega_j = j d_omega``, j = 0 .. nf - 1 (as
        :func:`gust_time_history` makes it): the window is ``T = 2 pi / d_omega`` long.
    gust_length : float
        The gust's length H (> 0, < U T / 2), in the velocity's length unit.
    amplitude : float
        Peak gust velocity (of either sign).
    samples : int, optional
        Time samples n (even, >= 2 (nf - 1)); the default 2 (nf - 1) puts the Nyquist
        frequency at the response's highest. Bins above the response's highest frequency
        are taken as zero response (a low-pass filter: a warning gives the fraction of
        the gust's energy lost there when it exceeds 1e-4).

    Returns
    -------
    GustTimeHistory

    Warns
    -----
    UserWarning
        When the response has not decayed within the window: more than 1e-3 of its peak
        is left in the window's last twentieth (the FFT wraps the tail around).

    Notes
    -----
    ``y = irfft(rfft(w_g) H)``: the discrete convolution of the sampled gust with the
    response, periodic in T. The gust starts a tenth of the window after its start, so
    the window shows the response ahead of the gust: zero (to ~1e-7 of the peak in the
    tests) for viscous damping. Structural damping g, a stiffness ``K (1 + i g)`` at every
    frequency, is not causal: with it a precursor of order g/10 of the peak appears ahead
    of the gust (2e-3 to 7e-3 for g = 0.02 on the example's wing). Use a viscous
    damping matrix for time histories where that matters.
    """
    from scipy.fft import irfft, rfft

    if not isinstance(response, GustResponse):
        raise ValueError(f"response must be a GustResponse, got {type(response)!r}")
    gust_length = _validate.positive("gust_length", gust_length)
    amplitude = _finite("amplitude", amplitude)
    omegas = response.frequencies
    nf = len(omegas)
    step = omegas[-1] / (nf - 1) if nf > 1 else 0.0
    if (
        nf < 2
        or abs(omegas[0]) > 0
        or not np.allclose(omegas, step * np.arange(nf), rtol=1e-10, atol=1e-12 * omegas[-1])
    ):
        raise ValueError(
            "response.frequencies must be an FFT grid omega_j = j d_omega, j = 0, 1, ..., "
            "starting at 0: make the response with gust_time_history, or with frequencies "
            "= 2 pi np.arange(nf) / duration"
        )
    if samples is None:
        samples = 2 * (nf - 1)
    if not isinstance(samples, int | np.integer) or samples % 2 or samples < 2 * (nf - 1):
        raise ValueError(
            f"samples must be an even whole number >= 2 (nf - 1) = {2 * (nf - 1)}, got {samples!r}"
        )
    period = 2.0 * np.pi / step
    dt = period / samples
    duration = gust_length / response.velocity
    lead = round(_LEAD * samples)
    if duration >= period * (1 - _LEAD) / 2:
        raise ValueError(
            f"gust_length {gust_length:g} lasts {duration:.4g} s at U = {response.velocity:g}, "
            f"too long for the response's window T = 2 pi / d_omega = {period:.4g} s: it "
            "must be under 0.45 T; use a finer frequency step (a longer duration)"
        )
    t = (np.arange(samples) - lead) * dt
    gust = np.where(
        (t >= 0) & (t <= duration),
        0.5 * amplitude * (1.0 - np.cos(2.0 * np.pi * t / duration)),
        0.0,
    )
    # The gust is sampled from t = 0 on: its transform takes the lead as a delay.
    spectrum = rfft(np.roll(gust, -lead))
    _warn_if_filtered(spectrum, nf)
    frf = np.zeros((samples // 2 + 1, response.coordinates.shape[1] + 1), dtype=complex)
    frf[:nf] = np.column_stack([response.coordinates, response.lift])
    # The Nyquist bin of a real signal must be real: its imaginary part has no time signal.
    frf[samples // 2] = frf[samples // 2].real
    out = np.roll(irfft(spectrum[:, None] * frf, n=samples, axis=0), lead, axis=0)
    _warn_if_not_decayed(out)
    return GustTimeHistory(
        time=t,
        gust_velocity=gust,
        coordinates=out[:, :-1],
        lift=out[:, -1],
        names=response.names,
        gust_length=gust_length,
        amplitude=amplitude,
        velocity=response.velocity,
    )


def gust_time_history(
    model: StructuralModel,
    table: KernelTable,
    *,
    mach: float,
    density: float,
    velocity: float,
    ref_chord: float,
    gust_length: float,
    amplitude: float,
    x_ref: float = 0.0,
    duration: float | None = None,
    samples: int | None = None,
    formulation: str = "modal",
) -> GustTimeHistory:
    """The ``1 - cos`` gust response in one call: :func:`gust_response` on the FFT's
    frequency grid, then :func:`one_minus_cosine`.

    Parameters
    ----------
    model, table, mach, density, velocity, ref_chord, x_ref, formulation
        As :func:`gust_response`.
    gust_length, amplitude : float
        As :func:`one_minus_cosine`.
    duration : float, optional
        Window T in seconds. Default: ``10 H/U`` plus the time for the slowest-decaying
        mode to fall to 1e-3, ``7 / (zeta_j omega_j)``, with its damping ratio in vacuo
        (``g_j / 2`` plus the viscous part) but at least 0.05, the air adding damping;
        a warning says when the response had not decayed.
    samples : int, optional
        Time samples n (even). Default: the next fast FFT length above ``T / dt`` with
        ``dt = H / (64 U)``, whose Nyquist frequency ``64 pi U / H`` is where the gust's
        spectrum has fallen by ~1e-5 (it decays as omega^-3). The response is computed
        exactly at ``omega_j = 2 pi j / T`` up to the
        smaller of the Nyquist frequency and :func:`gust_frequency_limit`; above that it
        is taken as zero (:func:`one_minus_cosine` warns if that loses gust energy).

    Returns
    -------
    GustTimeHistory
    """
    from scipy.fft import next_fast_len

    if not isinstance(model, StructuralModel):
        raise ValueError(f"model must be houbolt_tables.StructuralModel, got {type(model)!r}")
    velocity = _validate.positive("velocity", velocity)
    gust_length = _validate.positive("gust_length", gust_length)
    seconds = gust_length / velocity
    if duration is None:
        duration = 10.0 * seconds + _decay_time(model)
    duration = _validate.positive("duration", duration)
    if samples is None:
        samples = next_fast_len(int(np.ceil(duration / (seconds / 64.0) / 2.0))) * 2
    if not isinstance(samples, int | np.integer) or samples < 4 or samples % 2:
        raise ValueError(f"samples must be an even whole number >= 4, got {samples!r}")
    step = 2.0 * np.pi / duration
    limit = gust_frequency_limit(_gust_grid(model.modes), table, mach=mach, velocity=velocity)
    highest = samples // 2
    if limit / step < highest:
        highest = int(np.floor(limit / step * (1 + 1e-12)))
    response = gust_response(
        model,
        table,
        mach=mach,
        density=density,
        velocity=velocity,
        ref_chord=ref_chord,
        frequencies=step * np.arange(highest + 1),
        x_ref=x_ref,
        formulation=formulation,
    )
    return one_minus_cosine(
        response, gust_length=gust_length, amplitude=amplitude, samples=int(samples)
    )


def _decay_time(model: StructuralModel) -> float:
    """``max_j 7 / (zeta_j omega_j)`` over the elastic in-vacuo modes (e^-7 ~ 1e-3 of a
    free decay), zeta_j at least 0.05; 0 without elastic modes."""
    from scipy.linalg import eigh

    squares, shapes = eigh(model.stiffness, model.mass)
    omegas = np.sqrt(np.maximum(squares, 0.0))
    elastic = omegas > 1e-9 * max(omegas.max(), np.finfo(float).tiny)
    if not np.any(elastic):
        return 0.0
    shapes = shapes[:, elastic]
    modal_mass = np.einsum("ij,ik,kj->j", shapes, model.mass, shapes)
    viscous = np.einsum("ij,ik,kj->j", shapes, model.viscous_damping, shapes)
    hysteretic = np.einsum("ij,ik,kj->j", shapes, model.complex_stiffness.imag, shapes)
    omegas = omegas[elastic]
    zeta = viscous / (2 * modal_mass * omegas) + hysteretic / (2 * modal_mass * omegas**2)
    return float(np.max(7.0 / (np.maximum(zeta, 0.05) * omegas)))


def _warn_if_filtered(spectrum: NDArray, kept: int) -> None:
    energy = np.abs(spectrum) ** 2
    lost = energy[kept:].sum() / energy.sum()
    if lost > 1e-4:
        warnings.warn(
            f"{lost:.2g} of the gust's energy lies above the response's highest frequency "
            "(the table's limit, or the frequencies given), where the response is taken as "
            "zero: use a longer gust or narrower strips",
            UserWarning,
            stacklevel=3,
        )


def _warn_if_not_decayed(out: NDArray) -> None:
    peak = np.abs(out).max(axis=0)
    tail = np.abs(out[-max(1, len(out) // 20) :]).max(axis=0)
    ratio = float((tail / np.where(peak > 0, peak, 1.0)).max())
    if ratio > _DECAY_TOLERANCE:
        warnings.warn(
            f"the response has not decayed within the window: {ratio:.2g} of its peak is "
            "left in the window's last twentieth (and wraps around ahead of the gust); use "
            "a longer duration",
            UserWarning,
            stacklevel=3,
        )


# --------------------------------------------------------------------------- turbulence


def von_karman_psd(
    omega: ArrayLike, *, velocity: float, scale_length: float = 762.0, sigma: float = 1.0
) -> NDArray[np.float64]:
    """One-sided von Karman spectrum of the vertical gust velocity, per rad/s.

    ``Phi(omega) = sigma^2 L / (pi U) (1 + 8/3 (a L omega / U)^2)
    / (1 + (a L omega / U)^2)^(11/6)``, a = 1.339, L = ``scale_length`` (762 m = 2500 ft
    as CS-25.341); ``Int_0^inf Phi d omega = sigma^2`` (to 3e-4: 1.339 rounds the exact
    constant 1.33925...).
    """
    omega = _validate.frequencies(omega, name="omega")
    velocity = _validate.positive("velocity", velocity)
    scale_length = _validate.positive("scale_length", scale_length)
    sigma = _validate.positive("sigma", sigma)
    u2 = (VON_KARMAN_A * scale_length * omega / velocity) ** 2
    return (
        sigma**2 * scale_length / (np.pi * velocity) * (1 + 8.0 / 3.0 * u2) / (1 + u2) ** (11 / 6)
    )


@dataclass(frozen=True, eq=False)
class TurbulenceResponse:
    """RMS response to continuous von Karman turbulence.

    Attributes
    ----------
    names : tuple of str
        The outputs: the coordinates, then ``"lift"``.
    rms : ndarray
        RMS of each output for the RMS gust velocity ``sigma``.
    characteristic_frequency : ndarray
        ``N0 = (1/2 pi) sqrt(Int omega^2 Phi_y / Int Phi_y)`` of each output, Hz.
    coverage : float
        ``Int Phi d omega / sigma^2`` over the response's frequencies: the fraction of
        the gust's variance the integration saw (the rest is truncated).
    sigma, scale_length : float
    """

    names: tuple[str, ...]
    rms: NDArray[np.float64]
    characteristic_frequency: NDArray[np.float64]
    coverage: float
    sigma: float
    scale_length: float

    def __post_init__(self) -> None:
        for name in ("rms", "characteristic_frequency"):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "names", tuple(self.names))


def von_karman(
    response: GustResponse, *, scale_length: float = 762.0, sigma: float = 1.0
) -> TurbulenceResponse:
    """RMS and characteristic frequency of each output in von Karman turbulence.

    ``Phi_y = |H_y|^2 Phi`` (:func:`von_karman_psd`) is integrated over the range of
    ``response.frequencies`` (ascending) by the trapezoid rule on a fine grid: each
    interval of the response's frequencies split in 16, plus 4000 geometrically spaced
    points from ``1e-3 U / (a L)`` (the spectrum's knee is at ``U / (a L)``, far below
    most structural frequencies). ``H`` between the response's frequencies is a cubic
    spline of its real and imaginary parts (scipy CubicSpline), ``Phi`` is exact: give
    frequencies that resolve the resonances. Outside the range nothing is counted;
    :attr:`TurbulenceResponse.coverage` says how much of the gust's variance the range
    holds (the spectrum's tail decays as omega^-5/3).
    """
    from scipy.interpolate import CubicSpline

    if not isinstance(response, GustResponse):
        raise ValueError(f"response must be a GustResponse, got {type(response)!r}")
    omegas = response.frequencies
    if len(omegas) < 2 or np.any(np.diff(omegas) <= 0):
        raise ValueError(
            "response.frequencies must be at least two ascending frequencies to integrate "
            "the spectrum over"
        )
    scale_length = _validate.positive("scale_length", scale_length)
    knee = response.velocity / (VON_KARMAN_A * scale_length)
    split = np.linspace(0.0, 1.0, 17)[:-1]
    fine = (omegas[:-1, None] + np.diff(omegas)[:, None] * split).ravel()
    low = max(omegas[0], 1e-3 * knee)
    geometric = np.geomspace(low, omegas[-1], 4000) if low < omegas[-1] else omegas[-1:]
    fine = np.unique(np.concatenate([fine, geometric, omegas[-1:]]))
    frf = np.column_stack([response.coordinates, response.lift])
    frf = CubicSpline(omegas, frf.real, axis=0)(fine) + 1j * CubicSpline(omegas, frf.imag, axis=0)(
        fine
    )
    psd = von_karman_psd(fine, velocity=response.velocity, scale_length=scale_length, sigma=sigma)
    output_psd = np.abs(frf) ** 2 * psd[:, None]
    variance = _trapezoid(output_psd, fine, axis=0)
    second = _trapezoid(output_psd * fine[:, None] ** 2, fine, axis=0)
    safe = np.where(variance > 0, variance, 1.0)
    n0 = np.where(variance > 0, np.sqrt(second / safe), 0.0) / (2.0 * np.pi)
    return TurbulenceResponse(
        names=(*response.names, "lift"),
        rms=np.sqrt(variance),
        characteristic_frequency=n0,
        coverage=float(_trapezoid(psd, fine) / sigma**2),
        sigma=float(sigma),
        scale_length=scale_length,
    )


# --------------------------------------------------------------------------- checks


def _gust_grid(modes: Modes) -> BoxGrid:
    """The grid whose (symmetric) matrix the gust uses; modes checked."""
    if not isinstance(modes, Modes):
        raise ValueError(f"modes must be houbolt_tables.Modes, got {type(modes).__name__}")
    if modes.symmetry is Symmetry.ANTISYMMETRIC:
        raise ValueError(
            "modes are antisymmetric: a vertical gust uniform in span is symmetric and does "
            "no work on them; use the symmetric modes of the half grid"
        )
    grid = modes.grid
    return grid.with_symmetry(Symmetry.SYMMETRIC) if grid.symmetric else grid


def _mach(mach: object) -> float:
    if np.ndim(mach) != 0:
        raise ValueError(f"mach must be one number, got shape {np.shape(mach)}")
    return float(_validate.machs(np.asarray(mach))[()])


def _finite(name: str, value: object) -> float:
    if np.ndim(value) != 0:
        raise ValueError(f"{name} must be one number, got shape {np.shape(value)}")
    return float(_validate.real_array(name, value))


def _sequence(name: str, value: object) -> NDArray:
    arr = np.atleast_1d(np.asarray(value))
    if arr.ndim > 1 or arr.size == 0:
        raise ValueError(
            f"{name} must be one number or a non-empty 1-D sequence, got shape {np.shape(value)}"
        )
    return arr


def _trapezoid(y: NDArray, x: NDArray, axis: int = 0) -> NDArray:
    """The trapezoidal rule along ``axis`` (numpy 2's ``trapezoid``, which numpy 1.26, the
    Nastran environment's, lacks under that name)."""
    y = np.moveaxis(np.asarray(y), axis, 0)
    dx = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    return np.sum(0.5 * (y[1:] + y[:-1]) * dx, axis=0)
