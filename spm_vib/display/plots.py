"""Figures: workspace heat maps of the first natural frequency and the local VRI, response curves.

Figures are drawn with matplotlib's object API on an Agg canvas (no pyplot, no GUI, nothing
global changed) and written as PNG or SVG, chosen by the file suffix.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError
from ..base.extras import require_extra
from .outputs import FIGURE_SUFFIXES

require_extra("plots", "drawing figures")
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402 - after the check that it is installed
from matplotlib.figure import Figure  # noqa: E402

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..vibration.frf import FrequencyResponse

__all__ = [
    "FIGURE_SUFFIXES",
    "bode_figure",
    "check_figure_path",
    "heat_map_figure",
    "quantity_map_figure",
    "response_figure",
    "save_bode",
    "save_heat_maps",
    "save_quantity_map",
    "save_response",
]

#: Suffixes a figure can be written to.

_UNITS = {"x": "m", "y": "m", "z": "m", "tool_x": "m", "tool_y": "m", "tool_z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
_COORDINATE_LABELS = {
    "about_x": "rotation about x (rad)",
    "about_y": "rotation about y (rad)",
    "about_z": "rotation about z (rad)",
    "along_x": "translation along x (m)",
    "along_y": "translation along y (m)",
    "along_z": "translation along z (m)",
}


def check_figure_path(path: str | Path, name: str = "a figure file") -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` if it ends in one of :data:`FIGURE_SUFFIXES`.

    Args:
        name: what ``path`` is, for the message (e.g. a command-line option).

    Raises:
        InvalidArgumentError: another suffix (the message lists the valid ones).
    """
    path = Path(path)
    if path.suffix.lower() not in FIGURE_SUFFIXES:
        raise InvalidArgumentError(f"{name} must end in {' or '.join(FIGURE_SUFFIXES)}, got {str(path)!r}")
    return path


def _write(figure: Figure, path: Path, dpi: int = 120) -> Path:
    """Write ``figure`` as PNG or SVG (by suffix) to a ``path`` already checked by
    :func:`check_figure_path`, and return the path."""
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=dpi, format=path.suffix.lower()[1:])
    return path


def _axis_label(name: str) -> str:
    unit = _UNITS.get(name)
    return f"{name} ({unit})" if unit else name


def _map_panel(figure: Figure, ax: Axes, axes: Sequence[tuple[str, np.ndarray]], values: np.ndarray, title: str, colour_label: str, cmap: str) -> None:
    (name_1, axis_1), (name_2, axis_2) = axes
    grid = np.ma.masked_invalid(values.reshape(axis_1.size, axis_2.size))
    mesh = ax.pcolormesh(axis_2, axis_1, grid, shading="nearest", cmap=cmap)
    ax.set_xlabel(_axis_label(name_2))
    ax.set_ylabel(_axis_label(name_1))
    ax.set_title(title, fontsize=10)
    ax.set_aspect("auto")
    failed = np.argwhere(np.ma.getmaskarray(grid))
    if failed.size:
        ax.plot(axis_2[failed[:, 1]], axis_1[failed[:, 0]], "kx", markersize=5, label="failed pose")
        ax.legend(loc="upper right", fontsize=7)
    colorbar = figure.colorbar(mesh, ax=ax)
    colorbar.set_label(colour_label, fontsize=8)


def heat_map_figure(
    axes: Mapping[str, np.ndarray],
    first_frequency_hz: np.ndarray,
    vri: np.ndarray,
    title: str = "",
) -> Figure:
    """Heat maps over a workspace grid: the first natural frequency and the VRI per direction.

    Args:
        axes: the grid's axis values, in order (first axis slowest in the flat arrays), as
            :func:`spm_vib.sweeps.sweep.workspace_grid` returns them; one axis gives line plots.
        first_frequency_hz: per grid point (flat, NaN where the pose failed).
        vri: per grid point and direction (n x 6, :data:`DIRECTION_NAMES` order).
    """
    grid_axes = [(str(k), np.asarray(v, dtype=float)) for k, v in axes.items()]
    first_frequency_hz = np.asarray(first_frequency_hz, dtype=float).reshape(-1)
    vri = np.asarray(vri, dtype=float).reshape(-1, len(DIRECTION_NAMES))
    figure = Figure(figsize=(16, 7.5), layout="constrained")
    panels = figure.subplots(2, 4)
    flat = panels.reshape(-1)
    series = [("first natural frequency", first_frequency_hz, "Hz", "viridis")]
    series += [(f"local VRI {d}", vri[:, k], "VRI", "magma") for k, d in enumerate(DIRECTION_NAMES)]
    for ax, (label, values, unit, cmap) in zip(flat, series):
        _grid_panel(figure, ax, grid_axes, values, label, unit, cmap)
    for ax in flat[len(series) :]:
        ax.set_visible(False)
    if title:
        figure.suptitle(title)
    return figure


def save_heat_maps(path: str | Path, axes: Mapping[str, np.ndarray], first_frequency_hz: np.ndarray, vri: np.ndarray, title: str = "") -> Path:
    """:func:`heat_map_figure` written to ``path`` (PNG or SVG; checked before drawing)."""
    path = check_figure_path(path)
    return _write(heat_map_figure(axes, first_frequency_hz, vri, title), path)


def response_figure(time: np.ndarray, coordinates: np.ndarray, title: str = "", names: Sequence[str] = DIRECTION_NAMES) -> Figure:
    """Response curves: rotations (rad) and translations (m) of the platform against time (s).

    Args:
        coordinates: 6 x n_times platform coordinates ``q`` (rotations then translations).
    """
    time = np.asarray(time, dtype=float)
    coordinates = np.asarray(coordinates, dtype=float)
    figure = Figure(figsize=(10, 6.5), layout="constrained")
    top, bottom = figure.subplots(2, 1, sharex=True)
    for k in range(3):
        top.plot(time, coordinates[k], label=_COORDINATE_LABELS.get(names[k], names[k]))
        bottom.plot(time, coordinates[k + 3], label=_COORDINATE_LABELS.get(names[k + 3], names[k + 3]))
    top.set_ylabel("rotation (rad)")
    bottom.set_ylabel("translation (m)")
    bottom.set_xlabel("time (s)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    if title:
        figure.suptitle(title)
    return figure


def save_response(path: str | Path, time: np.ndarray, coordinates: np.ndarray, title: str = "") -> Path:
    """:func:`response_figure` written to ``path`` (PNG or SVG; checked before drawing)."""
    path = check_figure_path(path)
    return _write(response_figure(time, coordinates, title), path)


def bode_figure(response: FrequencyResponse, title: str = "") -> Figure:
    """Bode plot of a :class:`~spm_vib.vibration.frf.FrequencyResponse`: magnitude (log-log)
    and phase (degrees) against frequency (Hz), the damped natural frequencies marked."""
    figure = Figure(figsize=(9, 6.5), layout="constrained")
    top, bottom = figure.subplots(2, 1, sharex=True)
    top.loglog(response.frequency_hz, response.magnitude, lw=1.4)
    bottom.semilogx(response.frequency_hz, np.degrees(response.phase), lw=1.4)
    for f_d in response.damped_frequencies_hz[response.damped_frequencies_hz > 0]:
        for ax in (top, bottom):
            ax.axvline(f_d, color="0.6", lw=0.8, ls="--")
    top.set_ylabel(f"|{response.kind}| ({response.unit})")
    bottom.set_ylabel("phase (deg)")
    bottom.set_xlabel("frequency (Hz)")
    bottom.set_yticks([-180, -90, 0, 90, 180])
    for ax in (top, bottom):
        ax.grid(True, which="both", alpha=0.3)
    figure.suptitle(title or f"{response.kind}: {response.output} per {response.input} ({response.model} model)")
    return figure


def save_bode(path: str | Path, response: FrequencyResponse, title: str = "") -> Path:
    """:func:`bode_figure` written to ``path`` (PNG or SVG; checked before drawing)."""
    path = check_figure_path(path)
    return _write(bode_figure(response, title), path)


def _grid_panel(figure: Figure, ax: Axes, axes: list[tuple[str, np.ndarray]], values: np.ndarray, label: str, unit: str, cmap: str) -> None:
    """One quantity on one panel: a heat map over two grid axes, a line over one."""
    if len(axes) >= 2:
        _map_panel(figure, ax, axes[:2], values, label, unit, cmap)
        return
    name, axis = axes[0]
    ax.plot(axis, values, "o-")
    ax.set_xlabel(_axis_label(name))
    ax.set_ylabel(unit)
    ax.set_title(label, fontsize=10)
    ax.grid(True, alpha=0.3)


def quantity_map_figure(axes: Mapping[str, np.ndarray], values: np.ndarray, label: str, unit: str, title: str = "") -> Figure:
    """One quantity over a workspace grid (two axes: a heat map; one axis: a line), NaN where the pose failed."""
    grid_axes = [(str(k), np.asarray(v, dtype=float)) for k, v in axes.items()]
    values = np.asarray(values, dtype=float).reshape(-1)
    figure = Figure(figsize=(7, 5.5), layout="constrained")
    _grid_panel(figure, figure.subplots(), grid_axes, values, label, unit, "viridis")
    if title:
        figure.suptitle(title)
    return figure


def save_quantity_map(path: str | Path, axes: Mapping[str, np.ndarray], values: np.ndarray, label: str, unit: str, title: str = "") -> Path:
    """:func:`quantity_map_figure` written to ``path`` (PNG or SVG; checked before drawing)."""
    path = check_figure_path(path)
    return _write(quantity_map_figure(axes, values, label, unit, title), path)
