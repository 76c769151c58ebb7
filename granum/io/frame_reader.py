"""Reading a run's VTK frame series back as numpy arrays: the ``.pvd`` index and its frames.

A series is ``<prefix>.pvd`` listing ``<prefix>/<prefix>_<10-digit step>.vtu`` frames
(:mod:`granum.io.frames`). The index is read again whenever its file changed (size and
modification time), so a series of a run still in progress grows as the run writes; a frame the
index lists is complete, because both the frame and the index are written under a temporary name
and renamed (:mod:`granum.io.atomic`). A frame is read (with meshio) only when one of its arrays
is asked for; the last few frames read are kept (a 50,000-particle frame holds ~5 MB).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ElementTree
from collections import OrderedDict
from functools import cached_property
from pathlib import Path

import numpy as np

from ..errors import GranumError
from .pvd import read_entries


class RunReadError(GranumError, FileNotFoundError):
    """A run folder, or a part of it a reader asked for, is missing or unreadable."""


def empty_mesh(path: Path):
    """The frame of a moment without particles (a factory-fed run's first frame) as a mesh of
    zero points with its empty fields, which meshio cannot read (it concatenates no blocks);
    None when the file's grid is not empty."""
    import meshio

    piece = next(ElementTree.parse(path).getroot().iter("Piece"), None)
    if piece is None or piece.get("NumberOfPoints") != "0":
        return None
    fields = {}
    for group in piece.iter("PointData"):
        for array in group.iter("DataArray"):
            components = int(array.get("NumberOfComponents", "1"))
            shape = (0,) if components == 1 else (0, components)
            fields[array.get("Name")] = np.zeros(shape, dtype=np.dtype(array.get("type").lower()))
    return meshio.Mesh(np.zeros((0, 3)), [], point_data=fields)


class Frame:
    """One frame of a series: ``time`` (s), ``step``, ``index`` in the series, ``path``; its
    arrays are read on first use. ``frame["name"]`` is any field by name (point data, then
    cell data); ``fields`` lists them."""

    def __init__(self, series: FrameSeries, index: int, time: float, step: int, path: Path):
        self.series = series
        self.index = index
        self.time = time
        self.step = step
        self.path = path

    @cached_property
    def mesh(self):
        import meshio

        try:
            return meshio.read(self.path)
        except ValueError:
            empty = empty_mesh(self.path)
            if empty is None:
                raise
            return empty
        except FileNotFoundError:
            raise RunReadError(
                f"{self.path} is listed in {self.series.index_path.name} but is gone: the run "
                "was resumed from an earlier checkpoint and rewrote its frames after it; read "
                "the series again (run.frames[...] re-reads the index)") from None

    @property
    def fields(self) -> list[str]:
        names = list(self.mesh.point_data)
        return names + [n for n in self.mesh.cell_data if n not in names]

    def __getitem__(self, name: str) -> np.ndarray:
        mesh = self.mesh
        if name in mesh.point_data:
            return np.asarray(mesh.point_data[name])
        if name in mesh.cell_data:
            return np.concatenate([np.asarray(b) for b in mesh.cell_data[name]])
        raise KeyError(f"{self.path.name} has no field {name!r}; it has {self.fields}")

    @property
    def points(self) -> np.ndarray:
        return np.asarray(self.mesh.points)

    def names(self, kind: str) -> dict[int, str]:
        """``{index: name}`` from the frame's field data ``<kind>:<name>`` arrays holding an
        index (the writers name walls and materials so: ``wall:hopper`` → 0); empty without."""
        out = {}
        for key, value in self.mesh.field_data.items():
            prefix, _, name = key.partition(":")
            if prefix == kind and name and np.size(value) >= 1:
                out[int(np.asarray(value).reshape(-1)[0])] = name
        return dict(sorted(out.items()))

    def __repr__(self):
        return f"{type(self).__name__}(index={self.index}, step={self.step}, time={self.time!r})"


class _PointFrame(Frame):
    """A frame of points with ids: ``position`` (m), ``ids``, ``velocity`` (m/s),
    ``angular_velocity`` (rad/s), in the engine's slot order (not sorted by id: use ``ids``)."""

    @property
    def position(self) -> np.ndarray:
        return self.points

    @property
    def ids(self) -> np.ndarray:
        return self["id"]

    @property
    def velocity(self) -> np.ndarray:
        return self["velocity"]

    @property
    def angular_velocity(self) -> np.ndarray:
        return self["angular_velocity"]

    def __len__(self):
        return len(self.points)


class ParticleFrame(_PointFrame):
    """Particles at one output step: ``position`` (m), ``velocity`` (m/s), ``radius`` (m),
    ``ids``, ``material`` (index into the run's materials), ``angular_velocity`` (rad/s),
    ``force`` (N), ``mass`` (kg), all in the same order (the engine's slot order, not sorted
    by id: use ``ids``)."""

    @property
    def radius(self) -> np.ndarray:
        return self["radius"]

    @property
    def force(self) -> np.ndarray:
        return self["force"]

    @property
    def material(self) -> np.ndarray:
        return self["material"]

    @property
    def mass(self) -> np.ndarray:
        """Mass (kg): the frame's ``mass`` field if it has one, else the density of each
        particle's material (from the run's case) × the sphere volume 4/3 π r³."""
        if "mass" in self.mesh.point_data:
            return self["mass"]
        density = self.series.densities
        if density is None:
            raise RunReadError(
                f"{self.path.name} holds no mass and the run folder has no case (case.yaml or "
                "checkpoint.h5) to take the material densities from; pass density= to the "
                "analysis function")
        return density[self.material] * (4.0 / 3.0 * np.pi) * self.radius ** 3


class BodyFrame(_PointFrame):
    """Rigid bodies (clumps) at one output step (``bodies.pvd``, granum.io.vtk_bodies): one
    point per clump at its centre of mass — ``position`` (m), ``ids`` (stable body ids),
    ``velocity`` (m/s), ``angular_velocity`` (rad/s), ``mass`` (kg, the union's),
    ``quaternion`` (w, x, y, z: template frame → space) and ``template`` (index). The
    frame-series measurements (plane crossings, mass flow, residence, tracks) take these
    frames as they take particle frames, and then count clumps, not member spheres."""

    @property
    def mass(self) -> np.ndarray:
        return self["mass"]

    @property
    def quaternion(self) -> np.ndarray:
        return self["quaternion"]

    @property
    def template(self) -> np.ndarray:
        return self["template"]


class WallFrame(Frame):
    """Wall surfaces at one output step: ``points`` (m), ``triangles`` (vertex indices),
    ``wall`` (the wall index of each triangle), ``force`` (N) and ``torque`` (N·m) per
    triangle (each triangle carries its wall's total), and any other cell field by name."""

    @property
    def triangles(self) -> np.ndarray:
        blocks = [b.data for b in self.mesh.cells if b.type == "triangle"]
        return np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)

    @property
    def wall(self) -> np.ndarray:
        return self["wall"]

    @property
    def force(self) -> np.ndarray:
        return self["force"]

    @property
    def torque(self) -> np.ndarray:
        return self["torque"]

    @property
    def labels(self) -> dict[int, str]:
        """``{wall index: label}`` as series.csv names the walls (when the frame says)."""
        return self.names("wall")

    def surface(self, wall) -> tuple[np.ndarray, np.ndarray]:
        """Vertices and triangles (re-indexed) of wall number ``wall``, or of the wall with
        that label."""
        if isinstance(wall, str):
            index = {name: k for k, name in self.labels.items()}.get(wall)
            if index is None:
                raise KeyError(f"{self.path.name} has no wall labelled {wall!r}; it has "
                               f"{sorted(self.labels.values())}")
            wall = index
        faces = self.triangles[self.wall == wall]
        used, inverse = np.unique(faces, return_inverse=True)
        return self.points[used], inverse.reshape(faces.shape)


class ContactFrame(Frame):
    """Contacts at one output step, one row per contact (``line`` cells): ``pairs`` (n, 2)
    the particle ids of each contact, ``count``, ``on_wall``, and every cell field restricted
    to the contacts by name (``frame["normal_force"]``, ``frame["overlap"]``, and where the run
    wrote them ``frame["force"]``, ``frame["tangential_force"]``, ``frame["wall"]``, ...);
    ``names("material")`` / ``names("wall")`` map the index fields to names. A frame of a
    moment without contacts has count 0 (its marker cell is left out)."""

    def _lines(self):
        return [k for k, b in enumerate(self.mesh.cells) if b.type == "line"]

    def __getitem__(self, name: str) -> np.ndarray:
        mesh = self.mesh
        if name in mesh.cell_data:
            blocks = [np.asarray(mesh.cell_data[name][k]) for k in self._lines()]
            if not blocks:
                shape = np.asarray(mesh.cell_data[name][0]).shape[1:]
                return np.zeros((0, *shape), dtype=np.asarray(mesh.cell_data[name][0]).dtype)
            return np.concatenate(blocks)
        return super().__getitem__(name)

    @property
    def count(self) -> int:
        return int(sum(len(self.mesh.cells[k].data) for k in self._lines()))

    @property
    def pairs(self) -> np.ndarray:
        return np.stack([self["first"], self["second"]], axis=1)

    @property
    def normal_force(self) -> np.ndarray:
        return self["normal_force"]

    @property
    def on_wall(self) -> np.ndarray:
        """True for particle–wall contacts (``second`` = -1; their ``wall`` field says which),
        False for particle pairs."""
        return self["second"] < 0

    def __len__(self):
        return self.count


class BondFrame(ContactFrame):
    """Bonds at one output step (``bonds.pvd``, granum.io.vtk_bonds), one row per bond:
    ``pairs`` (n, 2) the particle ids, ``count``, ``intact`` (bool), and every cell field by
    name (``frame["normal_force"]``, ``frame["tensile_stress"]``, ``frame["mode"]``, ...); a
    frame without bonds has count 0 (its marker cell is left out)."""

    @property
    def intact(self) -> np.ndarray:
        return self["intact"].astype(bool)

    @property
    def on_wall(self) -> np.ndarray:  # a bond joins two particles
        return np.zeros(self.count, dtype=bool)


class FrameSeries:
    """The frames of one ``.pvd`` series: ``len``, ``times``, ``steps``, ``series[i]`` (negative
    counts from the end), ``at(time)`` (nearest frame), iteration (over the frames listed when
    it starts). The index is re-read whenever its file changed."""

    KEEP = 4

    def __init__(self, index_path: Path, frame_type: type[Frame] = Frame, densities=None):
        self.index_path = Path(index_path)
        self.frame_type = frame_type
        self.densities = densities
        self._stamp = None
        self._entries: list[tuple[float, int, str]] = []
        # the last few frames read, so frame.position then frame.velocity read the file once;
        # a few only: a 50,000-particle frame holds ~5 MB of arrays
        self._frames: OrderedDict[str, Frame] = OrderedDict()

    def _read(self) -> list[tuple[float, int, str]]:
        try:
            stat = os.stat(self.index_path)
        except FileNotFoundError:
            raise RunReadError(f"no {self.index_path.name} in {self.index_path.parent}: the run "
                               "wrote no such frames (add the writer under outputs) or has not "
                               "written its first frame yet") from None
        stamp = (stat.st_mtime_ns, stat.st_size, stat.st_ino)
        if stamp != self._stamp:
            entries = sorted(read_entries(self.index_path), key=lambda e: e[1])
            self._entries, self._stamp = entries, stamp
            self._frames.clear()  # a resumed run rewrites frames under the same names
        return self._entries

    def _frame(self, index: int, entry) -> Frame:
        time, step, name = entry
        frame = self._frames.get(name)
        if frame is None or frame.step != step or frame.time != time:
            frame = self.frame_type(self, index, time, step, self.index_path.parent / name)
            self._frames[name] = frame
            while len(self._frames) > self.KEEP:
                self._frames.popitem(last=False)
        self._frames.move_to_end(name)
        frame.index = index
        return frame

    def __len__(self) -> int:
        return len(self._read())

    @property
    def times(self) -> np.ndarray:
        return np.array([e[0] for e in self._read()], dtype=np.float64)

    @property
    def steps(self) -> np.ndarray:
        return np.array([e[1] for e in self._read()], dtype=np.int64)

    def __getitem__(self, index):
        """A frame by index, or a list of frames by slice (``run.frames[::10]``)."""
        entries = self._read()
        n = len(entries)
        if isinstance(index, slice):
            return [self._frame(k, entries[k]) for k in range(*index.indices(n))]
        if not isinstance(index, (int, np.integer)):
            raise TypeError(f"frames are indexed by a whole number or a slice, not {index!r} "
                            "(use .at(time) for a time)")
        if not -n <= index < n:
            raise IndexError(f"frame {index} of {self.index_path.name}, which lists {n} "
                             f"frame{'s' * (n != 1)} (0 … {n - 1})")
        index = int(index) % n
        return self._frame(index, entries[index])

    def at(self, time: float) -> Frame:
        """The frame nearest to ``time`` (s); the earlier one when two are as near."""
        times = self.times
        if times.size == 0:
            raise IndexError(f"{self.index_path.name} lists no frames yet")
        return self[int(np.argmin(np.abs(times - float(time))))]

    def __iter__(self):
        entries = list(self._read())
        for index, entry in enumerate(entries):
            yield self._frame(index, entry)

    def __repr__(self):
        return f"FrameSeries({self.index_path.name}, {len(self)} frames)"
