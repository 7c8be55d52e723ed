"""Static stiffness and compliance at the tool point (or any platform point), for each model.

Frame and order (docs/conventions.md, "Tool point"): robot axes at the point; deflection
``u = [dtheta; dp]`` (rad; m, the point's translation) and load ``L = [m; f]`` (N m about the
point; N), both in the order of :data:`~spm_vib.base.conventions.DIRECTION_NAMES`, so ``L . u`` is
the work and the matrices are symmetric (:mod:`.tool_point`). For a model ``M x'' + C x' + K x
= F`` with ``q = B x`` (``B`` its ``basis``):

    compliance  C_u = A B K^-1 B^T A^T        (u = C_u L; rad/(N m), m/N, rad/N, m/(N m))
    stiffness   K_u = C_u^+                   (L = K_u u)

about the assembled configuration, without gravity's or the load's geometric stiffness. The
overall and compliant models give a full-rank ``C_u`` and ``K_u = C_u^-1``. The ideal model
(rigid constraints) has ``rank C_u = d`` (its DOFs): the tool can deflect only inside the
``d``-dimensional ``mobility`` subspace, and ``K_u = C_u^+`` is its stiffness restricted to that
subspace; against any deflection outside it the stiffness is infinite. ``rank`` and
``mobility`` say so in every output.

Principal stiffnesses are those under a pure force (translational, the tool free to rotate) or
a pure moment (rotational, free to translate): the eigen-decomposition of the force-to-
translation block ``C_tt = C_u[3:6, 3:6]`` (m/N) and of the moment-to-rotation block ``C_rr =
C_u[0:3, 0:3]`` (rad/(N m)); principal stiffness ``1 / c_i`` along eigenvector ``v_i``, softest
first, ``inf`` where ``c_i`` is zero (a rigid direction of the ideal model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..base.conventions import RANK_RATIO
from ..base.errors import InvalidArgumentError
from ..base.options import ModelKind
from .model import VibrationModel
from .modes import orient_columns
from .tool_point import PlatformPoint, platform_point

__all__ = ["PrincipalStiffness", "ToolStiffness", "tool_stiffness"]


@dataclass(frozen=True)
class PrincipalStiffness:
    """Principal stiffnesses of one block, softest first.

    Attributes:
        values: N/m (translational) or N m/rad (rotational); ``inf`` for a rigid direction.
        directions: unit directions, one per column, robot axes (largest entry positive).
    """

    values: np.ndarray
    directions: np.ndarray


@dataclass(frozen=True)
class ToolStiffness:
    """Stiffness and compliance of one model at a platform point (module docstring).

    Attributes:
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        point: the platform point (:class:`~spm_vib.vibration.tool_point.PlatformPoint`).
        compliance: ``C_u`` (6 x 6).
        stiffness: ``K_u = C_u^+`` (6 x 6); on the ``mobility`` subspace only when ``rank < 6``.
        rank: rank of ``C_u`` (6, or the ideal model's DOFs).
        mobility: orthonormal basis (6 x rank) of the deflections the model allows.
        translational, rotational: principal stiffnesses under a pure force / pure moment.
    """

    model: str
    point: PlatformPoint
    compliance: np.ndarray
    stiffness: np.ndarray
    rank: int
    mobility: np.ndarray
    translational: PrincipalStiffness
    rotational: PrincipalStiffness

    @property
    def min_translational_stiffness(self) -> float:
        """The softest principal translational stiffness (N/m)."""
        return float(self.translational.values[0])

    def deflection(self, load: np.ndarray) -> np.ndarray:
        """``u = C_u L`` (rad, m) under a load ``L = [m; f]`` (N m, N) at the point."""
        load = np.asarray(load, dtype=float)
        if load.shape != (6,) or not np.all(np.isfinite(load)):
            raise InvalidArgumentError(f"load must be six finite numbers [m; f] (N m, N), got {load!r}")
        return self.compliance @ load


def _principal(block: np.ndarray, reference: float) -> PrincipalStiffness:
    compliances, vectors = np.linalg.eigh(0.5 * (block + block.T))
    rigid = compliances <= RANK_RATIO * reference
    with np.errstate(divide="ignore"):
        values = np.where(rigid, np.inf, 1.0 / np.where(rigid, 1.0, compliances))
    order = np.argsort(values, kind="stable")
    return PrincipalStiffness(values[order], orient_columns(vectors[:, order]))


def tool_stiffness(vibration: VibrationModel, *, model: ModelKind = "overall", point: np.ndarray | None = None) -> ToolStiffness:
    """Stiffness and compliance of ``vibration.structural(model)`` at ``point`` (platform frame, m;
    default the tool point).

    Rank and rigid directions are judged on the compliance made homogeneous with the robot's
    characteristic length ``L`` (rotations as displacements ``L dtheta``, moments as forces
    ``m / L``), so rad and m are not compared directly.

    Args:
        vibration: a :class:`~spm_vib.vibration.model.VibrationModel`.
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.

    Raises:
        InvalidArgumentError: unknown ``model`` or a bad ``point``.
    """
    structural = vibration.structural(model)
    where = platform_point(vibration, point)
    B = structural.basis
    compliance = where.A @ B @ np.linalg.solve(structural.K, B.T) @ where.A.T
    compliance = 0.5 * (compliance + compliance.T)
    length = vibration.mechanism.characteristic_length
    weight = np.array([length] * 3 + [1.0] * 3)
    homogeneous = compliance * weight[:, None] * weight[None, :]  # m/N throughout
    U, s, _ = np.linalg.svd(homogeneous)
    rank = int(np.sum(s > RANK_RATIO * s[0]))
    mobility = U[:, :rank] / weight[:, None]  # back to [dtheta; dp] directions
    mobility, _ = np.linalg.qr(mobility)
    stiffness = mobility @ np.linalg.inv(mobility.T @ compliance @ mobility) @ mobility.T
    return ToolStiffness(
        model=model,
        point=where,
        compliance=compliance,
        stiffness=0.5 * (stiffness + stiffness.T),
        rank=rank,
        mobility=orient_columns(mobility),
        translational=_principal(compliance[3:6, 3:6], float(s[0])),
        rotational=_principal(compliance[0:3, 0:3], float(s[0]) / length**2),
    )
