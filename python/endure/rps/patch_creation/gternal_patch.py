"""The GTernal robot as matplotlib patches (rps.patch_creation.gternal_patch, V2).

The outline is endure's own simple drawing of the robot (body, two wheels, one LED), in the body
frame with the robot facing +y, so a pose's heading theta rotates it by theta - pi/2.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np
from matplotlib.patches import PathPatch
from matplotlib.path import Path
from numpy.typing import NDArray


@dataclass
class GTERNALPatchData:
    """Vertices (K x 2, m, body frame), faces (lists of vertex indices) and face colours."""
    vertices: NDArray[np.floating]
    faces: list
    colors: NDArray[np.floating]


def _rectangle(cx, cy, w, h):
    return [[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2],
            [cx - w / 2, cy + h / 2]]


def gternal_patch() -> GTERNALPatchData:
    """The shared drawing: an octagonal gold body 0.11 m across, dark wheels on its sides and a
    white LED at the front."""
    r = 0.055
    body = [[r * np.cos(a), r * np.sin(a)] for a in np.linspace(np.pi / 8, 2 * np.pi + np.pi / 8,
                                                                 8, endpoint=False)]
    left_wheel = _rectangle(-0.052, 0.0, 0.008, 0.032)
    right_wheel = _rectangle(0.052, 0.0, 0.008, 0.032)
    led = [[0.012 * np.cos(a), 0.035 + 0.012 * np.sin(a)]
           for a in np.linspace(0, 2 * np.pi, 12, endpoint=False)]
    faces, vertices = [], []
    for shape in (body, left_wheel, right_wheel, led):
        faces.append(list(range(len(vertices), len(vertices) + len(shape))))
        vertices.extend(shape)
    colors = np.array([[0.89, 0.71, 0.15], [0.2, 0.2, 0.2], [0.2, 0.2, 0.2], [1.0, 1.0, 1.0]])
    return GTERNALPatchData(vertices=np.array(vertices), faces=faces, colors=colors)


class GTERNALRobotPatch:
    """The patches of one robot on `axes`: set_pose() moves them, set_led() colours the LED
    (RGB in [0, 255]), set_zorder() restacks them."""

    LED_FACE_IDX = 3

    def __init__(self, axes, pose, patch_data: Optional[GTERNALPatchData] = None):
        self._data = patch_data if patch_data is not None else gternal_patch()
        self._axes = axes
        self._patches = []
        for face, color in zip(self._data.faces, self._data.colors):
            patch = PathPatch(self._path(face, pose), facecolor=color, edgecolor="none",
                              zorder=2)
            axes.add_patch(patch)
            self._patches.append(patch)

    def set_pose(self, pose) -> None:
        for face, patch in zip(self._data.faces, self._patches):
            patch.set_path(self._path(face, pose))

    def set_led(self, rgb) -> None:
        self._patches[self.LED_FACE_IDX].set_facecolor(np.asarray(rgb, dtype=float) / 255.0)

    def set_zorder(self, zorder: int) -> None:
        for patch in self._patches:
            patch.set_zorder(zorder)

    def _path(self, face, pose):
        points = self._transform(self._data.vertices[face], pose)
        codes = [Path.MOVETO] + [Path.LINETO] * (len(points) - 1) + [Path.CLOSEPOLY]
        return Path(np.vstack([points, points[:1]]), codes)

    @staticmethod
    def _transform(body_verts, pose):
        """Body-frame vertices to the world: rotate by theta - pi/2, then shift to (x, y)."""
        a = float(pose[2]) - np.pi / 2
        c, s = np.cos(a), np.sin(a)
        return body_verts @ np.array([[c, s], [-s, c]]) + np.array([float(pose[0]),
                                                                      float(pose[1])])
