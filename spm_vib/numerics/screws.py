"""Screw algebra in the paper's order (twists ``[w; v_o]``, wrenches ``[f; m_o]``).

The constructors and :func:`wrench_row` take one screw or a stack of them along the leading
axes (``(..., 6)``, ``(..., 3)``), broadcast as numpy does; :func:`lie_product` takes one pair.
"""

from __future__ import annotations

import numpy as np

__all__ = ["cross", "force_wrench", "lie_product", "reciprocal_product", "revolute_screw", "torque_wrench", "wrench_row"]


def cross(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """``a x b`` along ``axis`` (the 3-vectors' axis; the other axes broadcast, as for stacks
    of vectors; give a negative ``axis`` when ``a`` and ``b`` differ in dimensions).
    ``np.cross`` costs ~15 us a call, this ~2 us."""
    if a.ndim == 1 and b.ndim == 1:
        return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    lead_a, lead_b, lead_out = ((slice(None),) * (axis % x.ndim) for x in (a, b, out))
    a0, a1, a2 = a[lead_a + (0,)], a[lead_a + (1,)], a[lead_a + (2,)]
    b0, b1, b2 = b[lead_b + (0,)], b[lead_b + (1,)], b[lead_b + (2,)]
    for k, (p, q, r, s) in enumerate(((a1, b2, a2, b1), (a2, b0, a0, b2), (a0, b1, a1, b0))):
        target = out[lead_out + (k,)]
        np.multiply(p, q, out=target)
        target -= r * s
    return out


def revolute_screw(axis: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Unit twist of a revolute joint about unit ``axis`` through ``point`` (m): ``[a; r x a]``."""
    return np.concatenate(np.broadcast_arrays(axis, cross(point, axis)), axis=-1)


def force_wrench(direction: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Unit force along ``direction`` through ``point`` (m): ``[f; r x f]``."""
    return np.concatenate(np.broadcast_arrays(direction, cross(point, direction)), axis=-1)


def torque_wrench(axis: np.ndarray) -> np.ndarray:
    """Unit pure torque about ``axis``: ``[0; t]``."""
    return np.concatenate([np.zeros_like(axis), axis], axis=-1)


def wrench_row(wrench: np.ndarray) -> np.ndarray:
    """Row ``r`` with ``r @ V == W o V`` for twists ``V = [w; v_o]``: ``[m_o, f]``."""
    return np.concatenate([wrench[..., 3:6], wrench[..., 0:3]], axis=-1)


def reciprocal_product(wrench: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """``W o V = f . v_o + m_o . w`` (W, power per unit twist) of one wrench; ``twist`` may be 6 x n."""
    return wrench_row(wrench) @ twist


def lie_product(s1: np.ndarray, s2: np.ndarray) -> np.ndarray:
    """Lie product of two twists (Appendix B): ``[w1 x w2; w1 x v2 - w2 x v1]``."""
    w1, v1, w2, v2 = s1[0:3], s1[3:6], s2[0:3], s2[3:6]
    return np.concatenate([cross(w1, w2), cross(w1, v2) - cross(w2, v1)])
