"""The rotation group SO(3): exponential, logarithm, and the differential of exp.

One small class in the style of jaxlie (Yi, B. *et al.*, "jaxlie: Lie groups for JAX",
https://github.com/brentyi/jaxlie): :class:`SO3` wraps a rotation matrix (or a batch of
them, shape ``(..., 3, 3)``) and offers ``exp``, ``log``, ``multiply``, ``inverse`` and
``apply``. Static helpers give ``hat``/``vee`` and the closed-form differential of the
exponential map ``dexp`` and its inverse ``dexpinv`` used by the Munthe-Kaas integrator.

Conventions (thesis chapter 3)
------------------------------
* ``exp(u)`` is the Rodrigues formula (3.21):
  ``exp(u) = I + sin|u|/|u| hat(u) + (1 - cos|u|)/|u|^2 hat(u)^2``.
* Orientation is reconstructed as ``R(t) = R(0) exp(u(t))`` (3.20) with the *body-frame*
  angular velocity ``omega`` (``Rdot = R hat(omega)``) and ``udot = dexp^{-1}_u(omega)`` (3.22).
  With this right-trivialised convention
  ``dexp^{-1}_u = I + 1/2 hat(u) + (1 - (|u|/2) cot(|u|/2)) / |u|^2 hat(u)^2``, which is the
  closed form (3.26) of the Bernoulli series (3.23) (B_1 = -1/2 enters with the sign of
  ``ad_{-u}``), and ``dexp_u = I - (1 - cos|u|)/|u|^2 hat(u) + (|u| - sin|u|)/|u|^3 hat(u)^2``
  so that ``exp(u + d) = exp(u) exp(dexp_u d + O(d^2))``.
  These are the "right Jacobian" and its inverse of Sola, Deray & Atchuthan,
  "A micro Lie theory for state estimation in robotics" (arXiv:1812.01537, eqs. 143-144);
  Iserles, Munthe-Kaas, Norsett & Zanna, "Lie-group methods", Acta Numerica 9 (2000) give
  the series.
* Small angles (|u| < 1e-3 rad) use Taylor series of every coefficient (errors < 1e-18).
* ``log`` goes through the unit quaternion (Shepperd's method) and ``2 atan2(|v|, w)``, which
  is accurate near 0 and near pi (as jaxlie's ``SO3.log``); the result has |u| <= pi.

Quaternions are scalar-first ``(w, x, y, z)`` with ``w >= 0`` on output.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["SO3", "FloatArray", "cross", "dexp_so3", "dexpinv_apply", "dexpinv_so3", "exp_so3", "hat", "vee"]

#: Arrays of float64 (the state, rotations, loads): the annotation used across the multibody code.
FloatArray = NDArray[np.float64]

_SMALL = 1e-3


def cross(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Cross product of (..., 3) arrays (broadcasting); a lean stand-in for ``np.cross``."""
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(b, dtype=float)
    if a_.ndim == 1 and b_.ndim == 1:
        a0, a1, a2 = a_.tolist()
        b0, b1, b2 = b_.tolist()
        return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    out = np.empty(np.broadcast_shapes(a_.shape, b_.shape))
    out[..., 0] = a_[..., 1] * b_[..., 2] - a_[..., 2] * b_[..., 1]
    out[..., 1] = a_[..., 2] * b_[..., 0] - a_[..., 0] * b_[..., 2]
    out[..., 2] = a_[..., 0] * b_[..., 1] - a_[..., 1] * b_[..., 0]
    return out


def hat(w: ArrayLike) -> FloatArray:
    """Skew-symmetric matrix of a vector, ``hat(w) @ p == cross(w, p)`` (thesis 2.57).

    Parameters
    ----------
    w : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    v = np.asarray(w, dtype=float)
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1] = -v[..., 2]
    out[..., 0, 2] = v[..., 1]
    out[..., 1, 0] = v[..., 2]
    out[..., 1, 2] = -v[..., 0]
    out[..., 2, 0] = -v[..., 1]
    out[..., 2, 1] = v[..., 0]
    return out


def vee(W: ArrayLike) -> FloatArray:
    """Inverse of :func:`hat`: the vector of the skew part of ``W``, shape (..., 3)."""
    M = np.asarray(W, dtype=float)
    v: FloatArray = 0.5 * np.stack(
        [M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]],
        axis=-1,
    )
    return v


def _theta2(u: FloatArray) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    th2 = np.einsum("...i,...i->...", u, u)
    th = np.sqrt(th2)
    small = th < _SMALL
    return th2, th, small


def _exp_coeffs(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """A = sin t / t, B = (1 - cos t)/t^2, C = (t - sin t)/t^3 with series below 1e-3."""
    th2, th, small = _theta2(u)
    ths = np.where(small, 1.0, th)
    A = np.where(small, 1.0 - th2 / 6.0 + th2 * th2 / 120.0, np.sin(ths) / ths)
    B = np.where(small, 0.5 - th2 / 24.0 + th2 * th2 / 720.0, (1.0 - np.cos(ths)) / ths**2)
    C = np.where(small, 1.0 / 6.0 - th2 / 120.0 + th2 * th2 / 5040.0, (ths - np.sin(ths)) / ths**3)
    return A, B, C


def exp_so3(u: ArrayLike) -> FloatArray:
    """Rodrigues formula (thesis 3.21): rotation matrix of the rotation vector ``u``.

    Parameters
    ----------
    u : array_like, shape (..., 3)
        Rotation vector (rad), axis times angle.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    v = np.asarray(u, dtype=float)
    A, B, _ = _exp_coeffs(v)
    U = hat(v)
    R: FloatArray = np.eye(3) + A[..., None, None] * U + B[..., None, None] * (U @ U)
    return R


def dexp_so3(u: ArrayLike) -> FloatArray:
    """Right-trivialised differential of exp, ``exp(u + d) ~ exp(u) exp(dexp_so3(u) @ d)``.

    ``dexp_u = I - (1 - cos t)/t^2 hat(u) + (t - sin t)/t^3 hat(u)^2`` with t = |u|, the sum of
    ``ad_{-u}^k / (k + 1)!`` (thesis 3.22-3.23; Sola et al. 2018 eq. 143).

    Parameters
    ----------
    u : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    v = np.asarray(u, dtype=float)
    _, B, C = _exp_coeffs(v)
    U = hat(v)
    J: FloatArray = np.eye(3) - B[..., None, None] * U + C[..., None, None] * (U @ U)
    return J


def _dexpinv_coeff(u: FloatArray) -> FloatArray:
    th2, th, small = _theta2(u)
    ths = np.where(small, 1.0, th)
    # (1 - (t/2) cot(t/2)) / t^2 = 1/12 + t^2/720 + t^4/30240 + ...
    D = np.where(
        small,
        1.0 / 12.0 + th2 / 720.0 + th2 * th2 / 30240.0,
        (1.0 - 0.5 * ths / np.tan(0.5 * ths)) / ths**2,
    )
    return D


def dexpinv_so3(u: ArrayLike) -> FloatArray:
    """Inverse of :func:`dexp_so3` in closed form (thesis 3.26).

    ``dexp^{-1}_u = I + 1/2 hat(u) + (1 - (t/2) cot(t/2))/t^2 hat(u)^2``, t = |u| < 2 pi;
    ``udot = dexpinv_so3(u) @ omega`` is the Munthe-Kaas ODE (3.22) for the body-frame
    angular velocity ``omega``.

    Parameters
    ----------
    u : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    v = np.asarray(u, dtype=float)
    D = _dexpinv_coeff(v)
    U = hat(v)
    J: FloatArray = np.eye(3) + 0.5 * U + D[..., None, None] * (U @ U)
    return J


def dexpinv_apply(u: ArrayLike, w: ArrayLike) -> FloatArray:
    """``dexp^{-1}_u(w)`` applied to vectors without forming matrices (thesis 3.26).

    Uses ``hat(u) w = u x w`` and ``hat(u)^2 w = u x (u x w)``; shapes (..., 3).
    """
    uu = np.asarray(u, dtype=float)
    ww = np.asarray(w, dtype=float)
    D = _dexpinv_coeff(uu)
    uw = cross(uu, ww)
    out: FloatArray = ww + 0.5 * uw + D[..., None] * cross(uu, uw)
    return out


def _quat_from_matrix(matrix: ArrayLike) -> FloatArray:
    """Shepperd's method, vectorised: the largest of (w, x, y, z) is computed first."""
    shape = np.shape(matrix)[:-2]
    R = np.asarray(matrix, dtype=float).reshape(-1, 3, 3)
    tr = np.trace(R, axis1=1, axis2=2)
    d = np.stack([tr, R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], axis=1)
    k = np.argmax(d, axis=1)
    q = np.empty((R.shape[0], 4))
    for case in range(4):
        m = k == case
        if not np.any(m):
            continue
        r = R[m]
        if case == 0:
            s = 2.0 * np.sqrt(1.0 + tr[m])
            q[m] = np.stack(
                [
                    0.25 * s,
                    (r[:, 2, 1] - r[:, 1, 2]) / s,
                    (r[:, 0, 2] - r[:, 2, 0]) / s,
                    (r[:, 1, 0] - r[:, 0, 1]) / s,
                ],
                axis=1,
            )
        elif case == 1:
            s = 2.0 * np.sqrt(1.0 + r[:, 0, 0] - r[:, 1, 1] - r[:, 2, 2])
            q[m] = np.stack(
                [
                    (r[:, 2, 1] - r[:, 1, 2]) / s,
                    0.25 * s,
                    (r[:, 0, 1] + r[:, 1, 0]) / s,
                    (r[:, 0, 2] + r[:, 2, 0]) / s,
                ],
                axis=1,
            )
        elif case == 2:
            s = 2.0 * np.sqrt(1.0 - r[:, 0, 0] + r[:, 1, 1] - r[:, 2, 2])
            q[m] = np.stack(
                [
                    (r[:, 0, 2] - r[:, 2, 0]) / s,
                    (r[:, 0, 1] + r[:, 1, 0]) / s,
                    0.25 * s,
                    (r[:, 1, 2] + r[:, 2, 1]) / s,
                ],
                axis=1,
            )
        else:
            s = 2.0 * np.sqrt(1.0 - r[:, 0, 0] - r[:, 1, 1] + r[:, 2, 2])
            q[m] = np.stack(
                [
                    (r[:, 1, 0] - r[:, 0, 1]) / s,
                    (r[:, 0, 2] + r[:, 2, 0]) / s,
                    (r[:, 1, 2] + r[:, 2, 1]) / s,
                    0.25 * s,
                ],
                axis=1,
            )
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    out: FloatArray = np.where(q[:, :1] < 0.0, -q, q).reshape(shape + (4,))
    return out


def _matrix_from_quat(quaternion: ArrayLike) -> FloatArray:
    q = np.asarray(quaternion, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


class SO3:
    """A rotation (or a batch of rotations), stored as a matrix of shape (..., 3, 3).

    ``R.apply(p)`` maps body-frame coordinates to the reference frame, ``R1.multiply(R2)``
    composes (``R1 @ R2``), ``SO3.exp(u)`` / ``R.log()`` map between the group and its
    algebra so(3) ~ R^3 (thesis 3.20-3.21).

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrix; not checked or re-orthonormalised.
    """

    __slots__ = ("matrix",)

    def __init__(self, matrix: ArrayLike):
        self.matrix: FloatArray = np.asarray(matrix, dtype=float)

    # construction -------------------------------------------------------------------------
    @classmethod
    def identity(cls) -> SO3:
        """The identity rotation."""
        return cls(np.eye(3))

    @classmethod
    def exp(cls, u: ArrayLike) -> SO3:
        """Exponential map (Rodrigues, thesis 3.21) of rotation vectors ``u`` (..., 3)."""
        return cls(exp_so3(u))

    @classmethod
    def from_quaternion(cls, q: ArrayLike) -> SO3:
        """From unit quaternions ``(w, x, y, z)`` (normalised here)."""
        return cls(_matrix_from_quat(q))

    @classmethod
    def from_rpy(cls, roll: float, pitch: float, yaw: float) -> SO3:
        """``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (intrinsic z-y-x Euler angles, rad)."""
        return cls(
            exp_so3(np.array([0.0, 0.0, yaw]))
            @ exp_so3(np.array([0.0, pitch, 0.0]))
            @ exp_so3(np.array([roll, 0.0, 0.0]))
        )

    # algebra ------------------------------------------------------------------------------
    hat = staticmethod(hat)
    vee = staticmethod(vee)
    dexp = staticmethod(dexp_so3)
    dexpinv = staticmethod(dexpinv_so3)

    def log(self) -> FloatArray:
        """Logarithm: rotation vector ``u`` with ``|u| <= pi`` and ``exp(u) == self``."""
        q = _quat_from_matrix(self.matrix)
        w = q[..., 0]
        v = q[..., 1:]
        n = np.linalg.norm(v, axis=-1)
        small = n < 1e-8
        ns = np.where(small, 1.0, n)
        # 2 atan2(n, w)/n, series 2/w (1 - n^2/(3 w^2)) when n -> 0 (w -> 1)
        factor = np.where(small, 2.0 / w * (1.0 - n * n / (3.0 * w * w)), 2.0 * np.arctan2(n, w) / ns)
        u: FloatArray = factor[..., None] * v
        return u

    # group operations ---------------------------------------------------------------------
    def multiply(self, other: SO3) -> SO3:
        """Composition ``self @ other``."""
        return SO3(self.matrix @ other.matrix)

    def __matmul__(self, other: object) -> SO3:
        if isinstance(other, SO3):
            return self.multiply(other)
        return NotImplemented

    def inverse(self) -> SO3:
        """Inverse rotation (the transpose)."""
        return SO3(np.swapaxes(self.matrix, -1, -2))

    def apply(self, p: ArrayLike) -> FloatArray:
        """Rotate points/vectors ``p`` (..., 3): ``R @ p``."""
        out: FloatArray = np.einsum("...ij,...j->...i", self.matrix, np.asarray(p, dtype=float))
        return out

    # conversions --------------------------------------------------------------------------
    def as_matrix(self) -> FloatArray:
        """The rotation matrix (..., 3, 3)."""
        return self.matrix

    def as_quaternion(self) -> FloatArray:
        """Unit quaternion ``(w, x, y, z)`` with ``w >= 0``, shape (..., 4)."""
        return _quat_from_matrix(self.matrix)

    def as_rpy(self) -> FloatArray:
        """Euler angles ``(roll, pitch, yaw)`` (rad) of ``Rz(yaw) Ry(pitch) Rx(roll)``."""
        R = self.matrix
        roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
        pitch = -np.arcsin(np.clip(R[..., 2, 0], -1.0, 1.0))
        yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
        return np.stack([roll, pitch, yaw], axis=-1)

    def __repr__(self) -> str:
        return f"SO3({self.matrix!r})"
