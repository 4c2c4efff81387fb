"""Added-mass matrices of 2D sections by collocation BEM (thesis 4.2-4.4).

Each body moving with unit velocity in x, in y or with unit angular velocity about its
reference point defines a unit potential phi_j (4.9) solving the exterior Neumann problem
(4.16)

    Laplace(phi_j) = 0 in the fluid,  dphi_j/dn = n_j on the body, phi_j -> 0 at infinity,

with ``n`` the outward normal (into the fluid) and ``n_3 = (r - r_ref) x n``. The boundary
integral equation (4.26) at a collocation node P_i reads, with ``c_i`` the free term,

    c_i phi(P_i) - int phi dG/dn dGamma = - int G dphi/dn dGamma,

discretised by linear elements into ``(diag(c) - A) phi = -B q`` (4.41). A and B depend
on the geometry only: they are assembled and LU-factorised once (:func:`assemble`) and
every unit potential is a back-substitution. The added-mass entries (4.19) are

    m_ij = -rho int phi_i dphi_j/dn dGamma   (kg/m per unit span; kg m/m, kg m^2/m)

from the fluid kinetic energy ``T = rho/2 int |grad phi|^2 dV = -rho/2 oint phi dphi/dn dGamma``
(Green's identity; the minus sign because ``n`` points into the fluid, the thesis uses the
inward normal). The integral is exact for the piecewise-linear phi and q.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import lu_factor, lu_solve

from wingbeat.bem.geometry import Polygon, check_bodies, thin_ellipse_section
from wingbeat.bem.kernels import GAUSS_S, GAUSS_W, assemble_kernel, free_terms
from wingbeat.errors import InputError

#: Order of the degrees of freedom of each body in an added-mass matrix.
ORDER = ("x", "y", "rotation")

#: Up to this many elements the dense LU runs on one BLAS thread: for these sizes a
#: threaded LU gains little and, on a loaded machine, can be 10-100 times slower.
SINGLE_THREAD_MAX = 2000

_CONTROLLER: Any = None  # a threadpoolctl.ThreadpoolController, made on first use


def _blas_limit(n: int) -> contextlib.AbstractContextManager[Any]:
    """Context limiting BLAS to one thread for systems of ``n <= SINGLE_THREAD_MAX`` unknowns."""
    global _CONTROLLER
    if n > SINGLE_THREAD_MAX:
        return contextlib.nullcontext()
    if _CONTROLLER is None:
        from threadpoolctl import ThreadpoolController

        _CONTROLLER = ThreadpoolController()
    limit: contextlib.AbstractContextManager[Any] = _CONTROLLER.limit(limits=1, user_api="blas")
    return limit


@dataclass
class BemSystem:
    """Assembled and factorised boundary element system for a set of bodies.

    Attributes
    ----------
    bodies : tuple of Polygon
        The bodies, in matrix order.
    nodes : ndarray, shape (N, 2)
        All nodes (m), body after body; ``N`` is the total number of elements.
    start, end : ndarray of int, shape (N,)
        Start and end node of each element.
    lengths : ndarray, shape (N,)
        Element lengths (m).
    normals : ndarray, shape (N, 2)
        Outward unit normals of the elements (into the fluid).
    body_slices : list of slice
        Node (and element) range of each body.
    A : ndarray, shape (N, N)
        Double-layer matrix from dG/dn (thesis 4.41).
    B : ndarray, shape (N, 2N)
        Single-layer matrix from G; column ``2e`` / ``2e+1`` multiplies dphi/dn at the
        start / end of element e.
    free_term : ndarray, shape (N,)
        Free terms c_i (fluid-side angle / 2 pi).
    """

    bodies: tuple[Polygon, ...]
    nodes: np.ndarray
    start: np.ndarray
    end: np.ndarray
    lengths: np.ndarray
    normals: np.ndarray
    body_slices: list[slice]
    A: np.ndarray
    B: np.ndarray
    free_term: np.ndarray
    _lu: tuple[Any, ...] | None = field(repr=False, default=None)  # scipy.linalg.lu_factor's (lu, piv)

    @property
    def n_elements(self) -> int:
        """Total number of boundary elements N of all bodies."""
        return int(self.nodes.shape[0])

    def solve(self, q: np.ndarray) -> np.ndarray:
        """Nodal potentials for element-end normal derivatives ``q``.

        Parameters
        ----------
        q : ndarray, shape (2N,) or (2N, m)
            dphi/dn (m/s per unit velocity) at the start (row 2e) and end (row 2e+1) of
            each element.

        Returns
        -------
        ndarray, shape (N,) or (N, m)
            Potential at the nodes (m^2/s per unit velocity).
        """
        with _blas_limit(self.n_elements):
            phi: np.ndarray = lu_solve(self._lu, -(self.B @ q), check_finite=False)
        return phi


def assemble(bodies: Polygon | Sequence[Polygon]) -> BemSystem:
    """Assemble A and B for one or several bodies and LU-factorise ``diag(c) - A``.

    Parameters
    ----------
    bodies : Polygon or sequence of Polygon
        Validated bodies (see :mod:`wingbeat.bem.geometry`); checked for overlap here.

    Raises
    ------
    InputError
        If no body is given or two bodies overlap.
    """
    if isinstance(bodies, Polygon):
        bodies = (bodies,)
    bodies = tuple(bodies)
    if not bodies:
        raise InputError("bodies", "no body given; need at least one")
    for k, b in enumerate(bodies):
        if not isinstance(b, Polygon):
            raise InputError(
                f"bodies[{k}]", "must be a Polygon (use wingbeat.bem.polygon(...) or a shape generator)"
            )
    check_bodies(bodies)
    sizes = [b.n_elements for b in bodies]
    offsets = np.concatenate(([0], np.cumsum(sizes)))
    nodes = np.ascontiguousarray(np.vstack([b.nodes for b in bodies]), dtype=np.float64)
    n = nodes.shape[0]
    start = np.arange(n, dtype=np.int64)
    end = np.empty(n, dtype=np.int64)
    for k in range(len(bodies)):
        idx = np.arange(offsets[k], offsets[k + 1])
        end[idx] = np.roll(idx, -1)
    A = np.empty((n, n))
    B = np.empty((n, 2 * n))
    assemble_kernel(nodes, end, GAUSS_S, GAUSS_W, A, B)
    c = np.empty(n)
    free_terms(A, offsets[:-1].astype(np.int64), offsets[1:].astype(np.int64), c)
    H = -A
    H[np.diag_indices(n)] += c
    d = nodes[end] - nodes[start]
    lengths = np.hypot(d[:, 0], d[:, 1])
    normals = np.column_stack((d[:, 1], -d[:, 0])) / lengths[:, None]
    slices = [slice(int(offsets[k]), int(offsets[k + 1])) for k in range(len(bodies))]
    with _blas_limit(n):
        lu = lu_factor(H, overwrite_a=True, check_finite=False)
    return BemSystem(bodies, nodes, start, end, lengths, normals, slices, A, B, c, lu)


def _reference_points(reference_points: ArrayLike | None, n_bodies: int) -> np.ndarray:
    if reference_points is None:
        return np.zeros((n_bodies, 2))
    ref = np.asarray(reference_points, dtype=float)
    if ref.shape == (2,):
        ref = np.tile(ref, (n_bodies, 1))
    if ref.shape != (n_bodies, 2):
        raise InputError(
            "reference_points", f"shape {ref.shape}; need one point (2,) or one per body ({n_bodies}, 2)"
        )
    if not np.all(np.isfinite(ref)):
        raise InputError("reference_points", "must be finite coordinates (m)")
    return ref


def unit_normal_derivatives(system: BemSystem, reference_points: ArrayLike | None = None) -> np.ndarray:
    """Neumann data of the 3k unit potentials (4.16) at the element ends.

    Returns
    -------
    ndarray, shape (2N, 3k)
        Column ``3k + 0/1/2`` is dphi/dn for unit x velocity, unit y velocity and unit
        angular velocity (rad/s, CCW) of body k about its reference point:
        ``n_x``, ``n_y`` and ``(r - r_ref) x n``; zero on the other bodies.
    """
    nb = len(system.bodies)
    ref = _reference_points(reference_points, nb)
    n = system.n_elements
    q = np.zeros((2 * n, 3 * nb))
    for k, sl in enumerate(system.body_slices):
        e = np.arange(sl.start, sl.stop)
        nx, ny = system.normals[e, 0], system.normals[e, 1]
        for row, node in ((2 * e, system.start[e]), (2 * e + 1, system.end[e])):
            rx = system.nodes[node, 0] - ref[k, 0]
            ry = system.nodes[node, 1] - ref[k, 1]
            q[row, 3 * k] = nx
            q[row, 3 * k + 1] = ny
            q[row, 3 * k + 2] = rx * ny - ry * nx
    return q


def boundary_integral(system: BemSystem, phi: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``int phi_i q_j dGamma`` for nodal ``phi`` (N, m) and element-end ``q`` (2N, p).

    Exact for linear phi and q on each element:
    ``L/6 [(2 phi_a + phi_b) q_a + (phi_a + 2 phi_b) q_b]``.
    """
    pa, pb = phi[system.start], phi[system.end]
    qa, qb = q[0::2], q[1::2]
    w = system.lengths[:, None] / 6.0
    integral: np.ndarray = (w * (2.0 * pa + pb)).T @ qa + (w * (pa + 2.0 * pb)).T @ qb
    return integral


def added_mass_matrix(
    bodies: Polygon | Sequence[Polygon] | BemSystem,
    density: float = 1.0,
    reference_points: ArrayLike | None = None,
    symmetrize: bool = True,
) -> np.ndarray:
    """Added-mass matrix (4.19) of one or several 2D bodies, per unit span.

    Parameters
    ----------
    bodies : Polygon, sequence of Polygon, or BemSystem
        The bodies (or an already assembled system, to reuse A and B).
    density : float
        Fluid density rho (kg/m^3), > 0.
    reference_points : None, (2,) or (k, 2)
        Point (m) about which each body's rotation is taken; origin if None.
    symmetrize : bool
        Return ``(M + M^T) / 2``. The collocation matrix is symmetric only up to the
        discretisation error (see the tests); the exact one is symmetric.

    Returns
    -------
    ndarray, shape (3k, 3k)
        Rows/columns ordered (x, y, rotation) per body: kg/m for translation entries,
        kg for translation-rotation, kg m for rotation-rotation (per metre of span).
    """
    density = float(density)
    if not np.isfinite(density) or density <= 0.0:
        raise InputError("density", f"is {density:g}; must be a finite density > 0 kg/m^3")
    system = bodies if isinstance(bodies, BemSystem) else assemble(bodies)
    q = unit_normal_derivatives(system, reference_points)
    phi = system.solve(q)
    m: np.ndarray = -density * boundary_integral(system, phi, q)
    if symmetrize:
        m = 0.5 * (m + m.T)
    return m


def section_added_mass(
    chord: float, thickness: float, pivot_fraction: float = 0.25, density: float = 1.0, elements: int = 300
) -> np.ndarray:
    """3 x 3 added-mass matrix of a thin elliptic section about its pivot, body frame.

    The section is :func:`~wingbeat.bem.geometry.thin_ellipse_section` (semi-axes
    chord/2 along the chord and ``thickness``); axes: body x along the chord from the
    leading to the trailing edge, body y normal to it, rotation about the pivot at
    ``pivot_fraction * chord`` behind the leading edge. Units as in
    :func:`added_mass_matrix` (density in kg/m^3).
    """
    body = thin_ellipse_section(chord, thickness, pivot_fraction, elements)
    return added_mass_matrix(body, density=density)
