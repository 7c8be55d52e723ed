"""Forward kinematics of a mechanism's Pinocchio tree over a stack of configurations.

What the Pinocchio model fixes (each joint's parent, placement on its parent and motion axis,
each frame's placement on its joint) is read once per mechanism into arrays; placements and
joint screws of N configurations then follow by compiled loops (:mod:`spm_vib.numerics.kernels`), frame
placements and Jacobians by array operations over the stack. Pinocchio stays the source of every number; this module only
evaluates its kinematics for many configurations at once. ``tests/test_tree_kinematics.py``
checks it against Pinocchio's own ``forwardKinematics``, ``computeJointJacobians``,
``updateFramePlacements`` and ``integrate`` (the frame Jacobians the assembly forms from them are checked against finite differences in ``tests/test_assembly_stack.py``).

Conventions: placements are world-from-joint (``data.oMi``) as rotations ``(N, njoints, 3, 3)``
and translations ``(N, njoints, 3)`` (m); screws are ``[w; v_o]`` (angular first, velocity of
the point at the world origin), the paper's order; Pinocchio's free-flyer velocity is ``[v; w]``
in the joint's own frame, as in ``pin.integrate``.

The tree holds one free-flyer (the platform) and 1-DOF revolute or prismatic joints about any
axis (what :class:`~spm_vib.description.mechanism.Mechanism` accepts).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..base.errors import InvalidArgumentError
from ..description.mechanism import Mechanism
from ..numerics import kernels
from ..numerics.rotations import quaternion_from_rotation
from .per_mechanism import per_mechanism

__all__ = ["FramePlacements", "TreeKinematics", "TreePlacements", "tree_kinematics"]


@dataclass(frozen=True)
class TreePlacements:
    """World placements of every joint of N configurations.

    Attributes:
        rotations: ``(N, njoints, 3, 3)``, world-from-joint axes.
        translations: ``(N, njoints, 3)``, joint origins in the world (m).
    """

    rotations: np.ndarray
    translations: np.ndarray

    def homogeneous(self) -> np.ndarray:
        """``(N, njoints, 4, 4)`` homogeneous matrices (as ``data.oMi[j].homogeneous``)."""
        n, nj = self.translations.shape[:2]
        out = np.zeros((n, nj, 4, 4))
        out[..., 0:3, 0:3] = self.rotations
        out[..., 0:3, 3] = self.translations
        out[..., 3, 3] = 1.0
        return out


@dataclass(frozen=True)
class FramePlacements:
    """World placements of every Pinocchio frame of N configurations.

    Attributes:
        rotations: ``(N, nframes, 3, 3)``; positions: ``(N, nframes, 3)`` (m).
    """

    rotations: np.ndarray
    positions: np.ndarray


class TreeKinematics:
    """The kinematic tables of one mechanism's tree, and its stacked forward kinematics.

    Attributes:
        nq, nv, njoints, nframes: sizes of the Pinocchio model.
        parents: parent joint of every joint (``model.parents``).
        frame_parents: parent joint of every frame.
        free_flyer: joint id of the free-flyer (the platform joint).
        supports: ``(njoints, nv)`` booleans: velocity columns that move joint ``j``'s frame.
    """

    def __init__(self, mechanism: Mechanism) -> None:
        model = mechanism.model
        self.nq, self.nv, self.njoints, self.nframes = model.nq, model.nv, model.njoints, len(model.frames)
        self.parents = np.array(model.parents, dtype=int)
        self.free_flyer = mechanism.platform_joint_id
        self.frame_parents = np.array([f.parentJoint for f in model.frames], dtype=np.int64)
        self.frame_rotations = np.array([f.placement.rotation for f in model.frames])
        self.frame_translations = np.array([f.placement.translation for f in model.frames])
        self.placement_rotations = np.array([M.rotation for M in model.jointPlacements])
        self.placement_translations = np.array([M.translation for M in model.jointPlacements])
        self.idx_q = np.array([j.idx_q for j in model.joints], dtype=int)
        self.idx_v = np.array([j.idx_v for j in model.joints], dtype=int)
        self.ff_q = int(model.idx_qs[self.free_flyer])
        self.ff_v = int(model.idx_vs[self.free_flyer])
        self.one_dof = np.array([j for j in range(1, model.njoints) if j != self.free_flyer], dtype=int)
        self.axes, self.revolute = self._motion_axes(model)
        self.one_dof_q = self.idx_q[self.one_dof]
        self.one_dof_v = self.idx_v[self.one_dof]
        self.kinds = np.zeros(model.njoints, dtype=np.int64)  # kernels.FREE_FLYER, REVOLUTE, PRISMATIC
        self.kinds[self.free_flyer] = kernels.FREE_FLYER
        self.kinds[self.one_dof] = np.where(self.revolute, kernels.REVOLUTE, kernels.PRISMATIC)
        self.joint_axes = np.zeros((model.njoints, 3))
        self.joint_axes[self.one_dof] = self.axes
        column_q = np.full(model.nv, -1, dtype=np.int64)  # the q index of each 1-DOF joint's velocity column
        column_q[self.one_dof_v] = self.one_dof_q
        self.integration = (column_q, np.int64(self.ff_q), np.arange(self.ff_v, self.ff_v + 6, dtype=np.int64))
        self.tables = (self.parents, self.kinds, self.placement_rotations, self.placement_translations, self.joint_axes, self.idx_q, self.idx_v)
        self.supports = np.zeros((model.njoints, model.nv), dtype=bool)
        for j in range(1, model.njoints):
            self.supports[j] = self.supports[self.parents[j]]
            start = self.idx_v[j]
            self.supports[j, start : start + model.joints[j].nv] = True
        self.frame_supports = self.supports[self.frame_parents]

    def _configurations(self, q: np.ndarray) -> np.ndarray:
        """``q`` as a C-contiguous float array (N, nq), checked: the compiled loops index it unchecked."""
        q = np.ascontiguousarray(q, dtype=float)
        if q.ndim != 2 or q.shape[1] != self.nq:
            raise InvalidArgumentError(f"configurations must be an array (N, {self.nq}), got shape {q.shape}")
        return q

    def _motion_axes(self, model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
        """Each 1-DOF joint's unit axis in its own frame and whether it is revolute, read from
        Pinocchio's joint Jacobian at the neutral configuration."""
        data = model.createData()
        q = pin.neutral(model)
        pin.computeJointJacobians(model, data, q)
        axes, revolute = [], []
        for j in self.one_dof:
            local = data.oMi[int(j)].actInv(pin.Motion(data.J[:, self.idx_v[j]]))
            is_revolute = np.linalg.norm(local.angular) > 0.5
            axes.append(local.angular if is_revolute else local.linear)
            revolute.append(is_revolute)
        return np.array(axes).reshape(-1, 3), np.array(revolute, dtype=bool)

    # -- placements ----------------------------------------------------------------------

    def placements(self, q: np.ndarray) -> TreePlacements:
        """World placement of every joint for configurations ``q`` (N, nq): ``data.oMi``."""
        q = self._configurations(q)
        rotations = np.empty((q.shape[0], self.njoints, 3, 3))
        translations = np.empty((q.shape[0], self.njoints, 3))
        parents, kinds, R_place, t_place, axes, idx_q, _ = self.tables
        kernels.placements(q, parents, kinds, R_place, t_place, axes, idx_q, rotations, translations)
        return TreePlacements(rotations, translations)

    def frames(self, placements: TreePlacements, frame_ids: np.ndarray | None = None) -> FramePlacements:
        """World placement of the frames ``frame_ids`` (default every frame): ``data.oMf``
        after ``updateFramePlacements``, as ``(N, k, 3, 3)`` and ``(N, k, 3)`` (:func:`spm_vib.numerics.kernels.frames`)."""
        R, t = np.ascontiguousarray(placements.rotations, dtype=float), np.ascontiguousarray(placements.translations, dtype=float)
        if R.shape[1:] != (self.njoints, 3, 3) or t.shape != (R.shape[0], self.njoints, 3):
            raise InvalidArgumentError(f"joint placements must be arrays (N, {self.njoints}, 3, 3) and (N, {self.njoints}, 3), got {R.shape} and {t.shape}")
        tables = (self.frame_parents, self.frame_rotations, self.frame_translations)  # every frame: the tables as they are
        if frame_ids is not None:
            frame_ids = np.asarray(frame_ids, dtype=np.int64)
            tables = tuple(table[frame_ids] for table in tables)
        rotations, positions = np.empty((R.shape[0], len(tables[0]), 3, 3)), np.empty((R.shape[0], len(tables[0]), 3))
        kernels.frames(R, t, *tables, rotations, positions)
        return FramePlacements(rotations, positions)

    def joint_screws(self, placements: TreePlacements) -> np.ndarray:
        """Every velocity column's world unit screw ``[w; v_o]`` (N, 6, nv): Pinocchio's
        ``data.J`` after ``computeJointJacobians``, angular part first.

        A revolute joint about world axis ``a`` through ``p`` has ``[a; p x a]``, a prismatic
        joint ``[0; a]``; the free-flyer's six columns are its local ``[v; w]`` basis moved to the world.
        """
        screws = np.empty((placements.rotations.shape[0], 6, self.nv))
        kernels.joint_screws(placements.rotations, placements.translations, self.kinds, self.joint_axes, self.idx_v, screws)
        return screws

    def integrate(self, q: np.ndarray, dv: np.ndarray) -> np.ndarray:
        """``pin.integrate(model, q, dv)`` for every row (N, nq) <- (N, nq), (N, nv): 1-DOF joints
        add, the free-flyer moves by ``exp6`` of its local ``[v; w]`` (:func:`spm_vib.numerics.kernels.integrate`)."""
        q, dv = self._configurations(q), np.ascontiguousarray(dv, dtype=float)
        if dv.shape != (q.shape[0], self.nv):
            raise InvalidArgumentError(f"velocity steps must be an array (N, {self.nv}) for {q.shape[0]} configurations, got shape {dv.shape}")
        out = np.empty_like(q)
        kernels.integrate(q, dv, self.integration, out)
        return out

    def free_flyer_configuration(self, rotations: np.ndarray, translations: np.ndarray) -> np.ndarray:
        """The free-flyer's XYZQUAT (N, 7) that puts its joint frame at world placements
        ``(rotations (N, 3, 3), translations (N, 3))`` (its parent is the world)."""
        R0, t0 = self.placement_rotations[self.free_flyer], self.placement_translations[self.free_flyer]
        R = R0.T @ rotations
        t = np.einsum("ij,nj->ni", R0.T, translations - t0)
        return np.concatenate([t, quaternion_from_rotation(R)], axis=1)


tree_kinematics = per_mechanism(TreeKinematics)
"""The :class:`TreeKinematics` of a mechanism, built once and kept for it."""
