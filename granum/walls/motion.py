"""Prescribed wall motion: translation, rotation, sinusoidal vibration, a table, compositions.

A motion is a rigid map of the wall's reference geometry (the geometry it was built with) at
time t: ``x(t) = R(t) x_ref + o(t)``, with the velocity field

    v(x, t) = ȯ(t) + ω(t) × (x - o(t))

so a wall point's velocity is known everywhere (contact velocities include the wall's motion:
a drum's surface speed, a vibrating sieve's stroke). Every motion starts at ``start`` (s): before
it the wall rests in its reference pose; ``stop`` (s, optional) freezes it afterwards.

Compose motions with :class:`Composed` or ``first.then(second)``: the second acts on the result
of the first, e.g. a tine spinning about its own axis (``Rotation``) carried along a field
(``Translation``): ``Rotation(...).then(Translation(...))``.

How the engine uses them (see :class:`granum.walls.tables.WallTables`): before each compiled
chunk of K steps the host evaluates the pose and velocities of every moving wall at the end of
each step of the chunk, and the kernel puts each wall at its exact pose at every step
(:func:`granum.kernels.mesh.pose_walls`). The geometry and contact velocities are therefore
exact at every step for any motion; there is no drift and no update-interval error.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigurationError, require_positive
from ..recording import keeps_arguments


def _vector(key, value, unit=""):
    vector = np.asarray(value, dtype=np.float64).reshape(-1)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        suffix = f" ({unit})" if unit else ""
        raise ConfigurationError(key, value, f"three finite numbers{suffix}")
    return vector


def _axis(key, value):
    vector = _vector(key, value)
    length = float(np.linalg.norm(vector))
    if length == 0.0:
        raise ConfigurationError(key, value, "a non-zero vector")
    return vector / length


def _time(key, value, allow_none=False):
    if value is None and allow_none:
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ConfigurationError(key, value, "a finite time (s)") from None
    if not math.isfinite(number):
        raise ConfigurationError(key, value, "a finite time (s)")
    return number


def rotation_matrices(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: (n, 3, 3) rotations by ``angles`` (rad) about the unit ``axis``."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s = np.sin(angles)[:, None, None]
    c = np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def _cross(a, b):
    return np.cross(a, b)


class Motion:
    """Base of prescribed motions (see the module docstring).

    Subclasses implement ``_local(s, active)`` for the time since start ``s`` (≥ 0, frozen at
    ``stop``) and return (R (n,3,3), o (n,3), ω (n,3), ȯ (n,3)); ``active`` is False before start
    and after stop, where the velocities are zero.
    """

    name = ""

    def __init__(self, start=0.0, stop=None):
        self.start = _time(f"{self.name}.start", start)
        self.stop = _time(f"{self.name}.stop", stop, allow_none=True)
        if self.stop is not None and self.stop <= self.start:
            raise ConfigurationError(f"{self.name}.stop", stop, f"a time after start = {start} s")

    def state(self, times):
        """Pose and velocities at ``times`` (s): (R (n,3,3), o (n,3), ω (n,3), ȯ (n,3))."""
        times = np.atleast_1d(np.asarray(times, dtype=np.float64))
        end = np.inf if self.stop is None else self.stop
        s = np.clip(times, self.start, end) - self.start
        active = (times >= self.start) & (times < end)
        rotation, offset, omega, rate = self._local(s, active)
        omega = np.where(active[:, None], omega, 0.0)
        rate = np.where(active[:, None], rate, 0.0)
        return rotation, offset, omega, rate

    def _local(self, s, active):
        raise NotImplementedError

    def pose(self, time: float):
        """(R (3,3), o (3,)) at one time."""
        rotation, offset, _, _ = self.state([time])
        return rotation[0], offset[0]

    def velocity_at(self, points, time: float) -> np.ndarray:
        """Velocity (n, 3) of the wall points now at ``points`` (m/s)."""
        _, offset, omega, rate = self.state([time])
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return rate[0] + _cross(omega[0], points - offset[0])

    def then(self, other: Motion) -> Composed:
        """This motion followed (in composition) by ``other``."""
        return Composed([self, other])

    def time_scale(self) -> float | None:
        """A time over which the motion's velocity changes appreciably (None: constant)."""
        return None


class Translation(Motion):
    """Translation at a constant ``velocity`` (m/s) from ``start`` to ``stop``."""

    name = "translation"

    @keeps_arguments
    def __init__(self, velocity, start=0.0, stop=None):
        super().__init__(start, stop)
        self.velocity = _vector("translation.velocity", velocity, "m/s")

    def _local(self, s, active):
        n = s.shape[0]
        return (np.broadcast_to(np.eye(3), (n, 3, 3)).copy(), s[:, None] * self.velocity,
                np.zeros((n, 3)), np.broadcast_to(self.velocity, (n, 3)).copy())

    def __repr__(self):
        return f"Translation(velocity={self.velocity.tolist()}, start={self.start})"


class Rotation(Motion):
    """Rotation about the axis through ``point`` along ``axis`` at ``angular_velocity`` (rad/s,
    right-hand rule) — or give ``rpm`` instead."""

    name = "rotation"

    @keeps_arguments
    def __init__(self, axis, angular_velocity=None, point=(0.0, 0.0, 0.0), rpm=None,
                 start=0.0, stop=None):
        super().__init__(start, stop)
        self.axis = _axis("rotation.axis", axis)
        self.point = _vector("rotation.point", point, "m")
        if (angular_velocity is None) == (rpm is None):
            raise ConfigurationError("rotation.angular_velocity", angular_velocity,
                                     "exactly one of angular_velocity (rad/s) or rpm")
        rate = float(angular_velocity) if rpm is None else float(rpm) * 2.0 * math.pi / 60.0
        if not math.isfinite(rate):
            raise ConfigurationError("rotation.angular_velocity", rate, "a finite number (rad/s)")
        self.angular_velocity = rate

    def _local(self, s, active):
        n = s.shape[0]
        rotation = rotation_matrices(self.axis, self.angular_velocity * s)
        offset = self.point - rotation @ self.point
        omega = np.broadcast_to(self.angular_velocity * self.axis, (n, 3)).copy()
        rate = -_cross(omega, rotation @ self.point)
        return rotation, offset, omega, rate

    def __repr__(self):
        return (f"Rotation(axis={self.axis.tolist()}, angular_velocity={self.angular_velocity}, "
                f"point={self.point.tolist()}, start={self.start})")


class Vibration(Motion):
    """Sinusoidal vibration along ``direction``: displacement
    ``amplitude · (sin(2π f s + phase) - sin(phase))`` (m), s = t - start, so the wall starts
    from its reference position. Peak speed 2π f × amplitude."""

    name = "vibration"

    @keeps_arguments
    def __init__(self, direction, amplitude, frequency, phase=0.0, start=0.0, stop=None):
        super().__init__(start, stop)
        self.direction = _axis("vibration.direction", direction)
        self.amplitude = require_positive("vibration.amplitude", amplitude, "m")
        self.frequency = require_positive("vibration.frequency", frequency, "Hz")
        self.phase = float(phase)

    def _local(self, s, active):
        n = s.shape[0]
        w = 2.0 * math.pi * self.frequency
        shift = self.amplitude * (np.sin(w * s + self.phase) - math.sin(self.phase))
        speed = self.amplitude * w * np.cos(w * s + self.phase)
        return (np.broadcast_to(np.eye(3), (n, 3, 3)).copy(), shift[:, None] * self.direction,
                np.zeros((n, 3)), speed[:, None] * self.direction)

    def time_scale(self):
        return 1.0 / self.frequency

    def __repr__(self):
        return (f"Vibration(direction={self.direction.tolist()}, amplitude={self.amplitude}, "
                f"frequency={self.frequency})")


def _quaternion_from_rotvec(rotvec):
    angle = np.linalg.norm(rotvec, axis=1)
    half = 0.5 * angle
    scale = np.where(angle > 0, np.sin(half) / np.where(angle > 0, angle, 1.0), 0.5)
    return np.column_stack([np.cos(half), rotvec * scale[:, None]])


def _matrix_from_quaternion(q):
    q = q / np.linalg.norm(q, axis=1)[:, None]
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


class Table(Motion):
    """A prescribed table of poses over time, linearly interpolated.

    ``times`` (n,) increasing (s, measured from ``start``); ``positions`` (n, 3): displacement of
    the wall (m) at those times; ``rotations`` (n, 3): orientation as rotation vectors
    (axis × angle, rad) about ``point`` (m, in the reference frame), interpolated by slerp.
    Either may be omitted (no displacement / no rotation). Before the first row the wall holds
    the first pose, after the last row the last pose (at rest). Velocities are those of the
    interpolation (constant within a row interval).
    """

    name = "table"

    @keeps_arguments
    def __init__(self, times, positions=None, rotations=None, point=(0.0, 0.0, 0.0), start=0.0):
        super().__init__(start, None)
        times = np.asarray(times, dtype=np.float64).reshape(-1)
        if times.size < 2 or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise ConfigurationError("table.times", times.tolist(),
                                     "two or more finite, strictly increasing times (s)")
        n = times.size
        self.times = times
        self.point = _vector("table.point", point, "m")
        for key, values in (("positions", positions), ("rotations", rotations)):
            if values is not None:
                array = np.asarray(values, dtype=np.float64)
                if array.shape != (n, 3) or not np.all(np.isfinite(array)):
                    raise ConfigurationError(f"table.{key}", np.shape(values),
                                             f"an array of shape ({n}, 3) of finite numbers")
        self.positions = (np.zeros((n, 3)) if positions is None
                          else np.asarray(positions, dtype=np.float64))
        self.rotations = (np.zeros((n, 3)) if rotations is None
                          else np.asarray(rotations, dtype=np.float64))
        quats = _quaternion_from_rotvec(self.rotations)
        for k in range(1, n):  # shortest path
            if np.dot(quats[k], quats[k - 1]) < 0:
                quats[k] = -quats[k]
        self._quats = quats

    def state(self, times):
        times = np.atleast_1d(np.asarray(times, dtype=np.float64))
        local = times - self.start
        tab = self.times
        k = np.clip(np.searchsorted(tab, local, side="right") - 1, 0, tab.size - 2)
        span = tab[k + 1] - tab[k]
        u = np.clip((local - tab[k]) / span, 0.0, 1.0)
        active = (local >= tab[0]) & (local < tab[-1])
        shift = self.positions[k] + u[:, None] * (self.positions[k + 1] - self.positions[k])
        shift_rate = (self.positions[k + 1] - self.positions[k]) / span[:, None]
        q0 = self._quats[k]
        q1 = self._quats[k + 1]
        dot = np.clip(np.sum(q0 * q1, axis=1), -1.0, 1.0)
        theta = np.arccos(dot)
        small = theta < 1e-12
        sin_theta = np.where(small, 1.0, np.sin(theta))
        a = np.where(small, 1.0 - u, np.sin((1.0 - u) * theta) / sin_theta)
        b = np.where(small, u, np.sin(u * theta) / sin_theta)
        q = a[:, None] * q0 + b[:, None] * q1
        rotation = _matrix_from_quaternion(q)
        rotated_point = rotation @ self.point
        # relative rotation over the row: angle 2θ about the axis of q1 q0⁻¹ (world frame)
        r0 = _matrix_from_quaternion(q0)
        r1 = _matrix_from_quaternion(q1)
        relative = r1 @ np.transpose(r0, (0, 2, 1))
        omega = _rotvec_from_matrix(relative) / span[:, None]
        offset = self.point + shift - rotated_point
        centre = self.point + shift
        # v(x) = ṡ + ω × (x - centre) for points rotating about the moving centre:
        # in the form ȯ + ω × (x - o): ȯ = ṡ + ω × (o - centre)
        rate = shift_rate + _cross(omega, offset - centre)
        omega = np.where(active[:, None], omega, 0.0)
        rate = np.where(active[:, None], rate, 0.0)
        return rotation, offset, omega, rate

    def time_scale(self):
        return float(np.min(np.diff(self.times)))


def _rotvec_from_matrix(matrix):
    trace = np.trace(matrix, axis1=1, axis2=2)
    angle = np.arccos(np.clip(0.5 * (trace - 1.0), -1.0, 1.0))
    axis = np.stack([matrix[:, 2, 1] - matrix[:, 1, 2], matrix[:, 0, 2] - matrix[:, 2, 0],
                     matrix[:, 1, 0] - matrix[:, 0, 1]], axis=-1)
    sin = np.sin(angle)
    scale = np.where(sin > 1e-12, angle / (2.0 * np.where(sin > 1e-12, sin, 1.0)), 0.5)
    return axis * scale[:, None]


class Composed(Motion):
    """Motions applied one after another: ``x(t) = M_n(... M_1(x_ref))``."""

    name = "composed"

    @keeps_arguments
    def __init__(self, motions):
        motions = list(motions)
        if not motions or not all(isinstance(m, Motion) for m in motions):
            raise ConfigurationError("composed.motions", motions, "a list of granum motions")
        flat = []
        for m in motions:
            flat.extend(m.motions if isinstance(m, Composed) else [m])
        self.motions = flat
        self.start = min(m.start for m in flat)
        self.stop = None

    def state(self, times):
        rotation, offset, omega, rate = self.motions[0].state(times)
        for m in self.motions[1:]:
            r2, o2, w2, od2 = m.state(times)
            # x = R2 (R1 x0 + o1) + o2;  ω = ω2 + R2 ω1;  ȯ = ω2 × (R2 o1) + R2 ȯ1 + ȯ2
            r2_o1 = np.einsum("nij,nj->ni", r2, offset)
            rate = _cross(w2, r2_o1) + np.einsum("nij,nj->ni", r2, rate) + od2
            omega = w2 + np.einsum("nij,nj->ni", r2, omega)
            offset = r2_o1 + o2
            rotation = r2 @ rotation
        return rotation, offset, omega, rate

    def then(self, other):
        return Composed(self.motions + [other])

    def time_scale(self):
        scales = [m.time_scale() for m in self.motions if m.time_scale() is not None]
        return min(scales) if scales else None

    def __repr__(self):
        return f"Composed({self.motions!r})"


MOTIONS = {cls.name: cls for cls in (Translation, Rotation, Vibration, Table, Composed)}


def make_motion(spec) -> Motion | None:
    """A motion from an instance, None, or a mapping ``{"type": name, ...}`` (case files; also
    spelt ``{"motion": name, ...}``); a list of those composes them."""
    if spec is None or isinstance(spec, Motion):
        return spec
    if isinstance(spec, (list, tuple)):
        return Composed([make_motion(s) for s in spec])
    if isinstance(spec, dict):
        params = dict(spec)
        from ..errors import pop_kind

        name = pop_kind(params, "motion", "motion")
        if name not in MOTIONS or name == "composed":
            from ..errors import UnknownNameError

            raise UnknownNameError("wall motion", str(name),
                                   [k for k in MOTIONS if k != "composed"])
        return MOTIONS[name](**params)
    raise ConfigurationError("motion", spec, "a granum motion, a mapping or a list of them")
