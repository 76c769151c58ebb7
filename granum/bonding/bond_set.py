"""The bonds of a simulation, on the host: a slot owner (granum.slots) that keeps the arrays of
the bond pass (granum.kernels.bundles.Bonds), follows the particles through sorting and
deletion, records breakages and goes into the checkpoint.

A bond is made once, between two particles, from a bond law (granum.models.bond): its four
stiffnesses (``law.stiffnesses(bond_radius, length)``, the length being the centre distance
when it is made), its radius R̄ = λ̄ min(R_A, R_B), its strengths (drawn per bond from the law's
distribution, seeded) and its viscous damping coefficients (a damping ratio β of the critical
damping 2 √(m* K) of each mode, m* and I* the pair's reduced mass and moment of inertia). Then the
kernel updates its stored forces and moments every step.

A broken bond keeps its row (``broken`` 1 tensile, 2 shear; ParaView hides it by that field)
and is recorded once, when the host collects the steps just run (``collect``): the time it
broke, where, how, and the ids of its two particles. A bond one of whose particles is deleted
(an outlet) is dropped; its record, if it broke before, stays.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import TimeStepError, require_range
from ..kernels.bonds import LOAD_WIDTH, STATE_WIDTH
from ..kernels.bundles import Bonds
from ..models.bond.strength import sample_strengths

#: the per-bond arrays, in the order of granum.kernels.bundles.Bonds (before the CSR and base)
_FIELDS = ("pair", "stiffness", "damping", "radius", "length", "strength", "state", "stress",
           "broken", "break_step", "break_point", "load")
#: host-only per-bond arrays that a checkpoint also keeps
_HOST_FIELDS = ("law",)
_RECORD_FIELDS = ("time", "point", "mode", "ids")
#: the default time step's share of the bonds' stability limit (critical_time_step): ω dt ≤ 0.4
#: in the stiffest mode keeps velocity Verlet's energy error in it below ~2 % (it scales as
#: (ω dt)²/8), and leaves room for the contact law that acts beside the bond
BOND_TIME_STEP_FRACTION = 0.2
_NO_ROWS = np.zeros((0, 3))


class BondSet:
    """Bonds between particle slots of ``particles`` (granum.state.ParticleState): per-bond
    arrays (see granum.kernels.bundles.Bonds), ``law`` (B,) the index of each bond's law in
    ``laws``, and the breakage records (``records``)."""

    def __init__(self, particles):
        self.particles = particles
        self.laws: list = []
        self.pair = np.zeros((0, 2), dtype=np.int64)
        self.stiffness = np.zeros((0, 4))
        self.damping = np.zeros((0, 4))
        self.radius = np.zeros(0)
        self.length = np.zeros(0)
        self.strength = np.zeros((0, 2))
        self.state = np.zeros((0, STATE_WIDTH))
        self.stress = np.zeros((0, 2))
        self.broken = np.zeros(0, dtype=np.int64)
        self.break_step = np.zeros(0, dtype=np.int64)
        self.break_point = np.zeros((0, 3))
        self.load = np.zeros((0, LOAD_WIDTH))
        self.law = np.zeros(0, dtype=np.int64)
        self.records = {"time": np.zeros(0), "point": np.zeros((0, 3)),
                        "mode": np.zeros(0, dtype=np.int64), "ids": np.zeros((0, 2), np.int64)}
        self._csr = None
        self._extra = (_NO_ROWS, _NO_ROWS)
        self._mass_damping = np.zeros(1)

    @property
    def mass_damping(self) -> float:
        """γ (1/s): mass-proportional damping -γ m v, -γ I ω on every bonded particle
        (granum.kernels.bonds), so quasi-static tests settle; 0 (default) for none."""
        return float(self._mass_damping[0])

    @mass_damping.setter
    def mass_damping(self, value: float) -> None:
        self._mass_damping = np.array([require_range("bond_damping.mass_damping", value, 0.0,
                                                     math.inf, high_open=True, unit="1/s")])

    def __len__(self) -> int:
        return self.pair.shape[0]

    @property
    def intact(self) -> np.ndarray:
        """(B,) bool: the bonds that still hold."""
        return self.broken == 0

    @property
    def broken_count(self) -> int:
        """Bonds broken so far: the recorded breaks, which stay when a particle of a broken
        bond leaves the simulation (an outlet, an escape) and its row goes."""
        return int(self.records["time"].shape[0])

    # -- making bonds ------------------------------------------------------------------------
    def add(self, law, pairs, rng, damping_ratio: float = 0.0) -> np.ndarray:
        """Bond the particle slots ``pairs`` (P, 2) with ``law``; returns the new bonds' rows.
        The caller has checked the pairs (granum.bonding.api)."""
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        count = pairs.shape[0]
        s = self.particles
        a, b = pairs[:, 0], pairs[:, 1]
        length = np.linalg.norm(s.position[b] - s.position[a], axis=1)
        radius = law.radius_multiplier * np.minimum(s.radius[a], s.radius[b])
        stiffness = np.array([law.stiffnesses(float(r), float(d)) for r, d in zip(
            radius, length, strict=True)]).reshape(count, 4)
        mass = _reduced(s.inv_mass[a], s.inv_mass[b])
        inertia = _reduced(s.inv_inertia[a], s.inv_inertia[b])
        reduced = np.stack([mass, mass, inertia, inertia], axis=1)
        damping = 2.0 * damping_ratio * np.sqrt(reduced * stiffness)
        strength = np.stack([
            sample_strengths(law.tensile_strength, count, law.strength_distribution,
                             law.strength_spread, rng),
            sample_strengths(law.shear_strength, count, law.strength_distribution,
                             law.strength_spread, rng)], axis=1)
        state = np.zeros((count, STATE_WIDTH))
        state[:, 8:11] = (s.position[b] - s.position[a]) / length[:, None]
        index = next((k for k, known in enumerate(self.laws) if known == law), None)
        if index is None:
            index = len(self.laws)
            self.laws.append(law)
        new = {"pair": pairs, "stiffness": stiffness, "damping": damping, "radius": radius,
               "length": length,
               "strength": strength, "state": state, "stress": np.zeros((count, 2)),
               "broken": np.zeros(count, dtype=np.int64),
               "break_step": np.full(count, -1, dtype=np.int64),
               "break_point": np.zeros((count, 3)), "load": np.zeros((count, LOAD_WIDTH)),
               "law": np.full(count, index, dtype=np.int64)}
        first = len(self)
        for name, values in new.items():
            setattr(self, name, np.concatenate([getattr(self, name), values]))
        self._csr = None
        return np.arange(first, first + count)

    # -- the kernel's bundle -----------------------------------------------------------------
    def bundle(self, base_force: np.ndarray, base_torque: np.ndarray) -> Bonds:
        """The kernel's arrays; ``base_*`` the host's external loads (or (0, 3))."""
        n = len(self.particles)
        if self._csr is None or self._csr[0].shape[0] != n + 1:
            self._csr = _bond_lists(self.pair, n)
        arrays = {name: getattr(self, name) for name in _FIELDS}
        if not self.damping.any():  # the kernel skips the damping terms
            arrays["damping"] = self.damping[:0]
        return Bonds(**arrays, particle_start=self._csr[0], particle_bonds=self._csr[1],
                     base_force=base_force, base_torque=base_torque,
                     mass_damping=self._mass_damping)

    def pass_slot(self) -> tuple[np.ndarray, np.ndarray]:
        """The (N, 3) force and torque rows the bond pass writes (granum.passes), kept between
        steps (the kernel overwrites every row at each step)."""
        n = len(self.particles)
        if self._extra[0].shape[0] != n:
            self._extra = (np.zeros((n, 3)), np.zeros((n, 3)))
        return self._extra

    # -- after a call of the stepper ---------------------------------------------------------
    def collect(self, time_at_step) -> int:
        """Record the bonds that broke in the steps just run: ``time_at_step(k)`` is the
        simulated time at the end of step k of that call (the kernel wrote k). Returns how
        many broke."""
        fresh = np.flatnonzero(self.break_step >= 0)
        if fresh.size == 0:
            return 0
        ids = self.particles.ids
        steps = self.break_step[fresh]
        new = {"time": np.asarray(time_at_step(steps), dtype=float).reshape(-1),
               "point": self.break_point[fresh], "mode": self.broken[fresh],
               "ids": ids[self.pair[fresh]]}
        order = np.lexsort((new["ids"][:, 1], new["ids"][:, 0], new["time"]))
        for name in _RECORD_FIELDS:
            self.records[name] = np.concatenate([self.records[name], new[name][order]])
        self.break_step[fresh] = -1  # recorded: the kernel writes a step only when one breaks
        return int(fresh.size)

    # -- measurements ------------------------------------------------------------------------
    def elastic_energy(self) -> float:
        """The strain energy the intact bonds store (J): ½ F_n²/K_n + ½ |F_s|²/K_s
        + ½ M_t²/K_t + ½ |M_b|²/K_b (linear springs)."""
        if len(self) == 0:
            return 0.0
        state, k = self.state, self.stiffness
        energy = (state[:, 0] ** 2 / k[:, 0] + np.sum(state[:, 1:4] ** 2, axis=1) / k[:, 1]
                  + state[:, 4] ** 2 / k[:, 2] + np.sum(state[:, 5:8] ** 2, axis=1) / k[:, 3])
        return float(0.5 * np.sum(energy[self.intact]))

    def critical_time_step(self) -> float:
        """A lower bound of the stability limit of the bond springs (s), math.inf without
        bonds: 2/ω_max with ω_max² bounded by Gershgorin's theorem on each particle's row of
        the stiffness matrix, ω_i² ≤ 2 Σ K / m_i over its bonds (translation: the larger
        of K_n and K_s; rotation, with I_i: the larger of K_t and K_b + K_s l², the shear
        spring acting at the lever l = the sphere's radius); a bound where the bonded spheres
        have one mass (the theorem applies to M⁻¹K there), an estimate otherwise. Exact for
        two equal spheres in tension. Frozen particles (zero inverse mass) set no limit. Every
        bond made counts, broken or not, so the step a run was prepared with stays the step
        it reports and checks as its bonds break."""
        if len(self) == 0:
            return math.inf
        s = self.particles
        pair = self.pair
        k = self.stiffness
        n = len(s)
        translation = np.zeros(n)
        rotation = np.zeros(n)
        for side in (0, 1):
            ends = pair[:, side]
            lever = s.radius[ends]
            np.add.at(translation, ends, np.maximum(k[:, 0], k[:, 1]))
            np.add.at(rotation, ends, np.maximum(k[:, 2], k[:, 3] + k[:, 1] * lever ** 2))
        omega_squared = np.maximum(2.0 * translation * s.inv_mass, 2.0 * rotation * s.inv_inertia)
        largest = float(omega_squared.max())
        return 2.0 / math.sqrt(largest) if largest > 0.0 else math.inf

    def check_time_step(self, dt: float, allow_large: bool, limit: float | None = None) -> None:
        """TimeStepError if dt is above the bonds' stability limit, or above 2/γ of the mass
        damping (explicit damping is stable for γ dt < 2)."""
        if self.mass_damping * dt >= 2.0 and len(self):
            raise TimeStepError(f"dt = {dt:.4g} s with bonds.mass_damping = "
                                f"{self.mass_damping:.4g} 1/s: explicit damping needs "
                                f"mass_damping × dt < 2; use dt < {2.0 / self.mass_damping:.4g} s")
        limit = self.critical_time_step() if limit is None else limit
        if dt > limit and not allow_large:
            raise TimeStepError(
                f"dt = {dt:.4g} s is above the stability limit of the bonds, {limit:.4g} s "
                f"(2/ω of the stiffest bonded particle): use dt ≤ {limit:.4g} s, softer or "
                "fewer bonds, or pass allow_large_time_step=True")

    # -- slot owner (granum.slots) -----------------------------------------------------------
    def reindex(self, old_of_new: np.ndarray) -> None:
        if len(self) == 0:
            self._csr = None
            return
        old_count = int(max(old_of_new.max(initial=-1) + 1, self.pair.max() + 1))
        new_of_old = np.full(old_count, -1, dtype=np.int64)
        kept = old_of_new >= 0
        new_of_old[old_of_new[kept]] = np.flatnonzero(kept)
        pair = new_of_old[self.pair]
        alive = (pair >= 0).all(axis=1)
        if not alive.all():
            for name in (*_FIELDS, *_HOST_FIELDS):
                setattr(self, name, getattr(self, name)[alive])
            pair = pair[alive]
        self.pair = pair
        self._csr = None

    def checkpoint_fields(self) -> dict:
        fields = {f"bonds.{name}": getattr(self, name) for name in (*_FIELDS, *_HOST_FIELDS)}
        fields["bonds._mass_damping"] = self._mass_damping
        fields.update({f"bonds.records.{name}": self.records[name] for name in _RECORD_FIELDS})
        return fields

    def restore_fields(self, fields: dict) -> None:
        for name, value in fields.items():
            parts = name.split(".")
            if parts[1] == "records":
                self.records[parts[2]] = np.array(value, copy=True)
            else:
                setattr(self, parts[1], np.array(value, copy=True, order="C"))
        self._csr = None


def _reduced(inv_a: np.ndarray, inv_b: np.ndarray) -> np.ndarray:
    """m* = 1/(1/m_A + 1/m_B) from inverse masses (a frozen particle: the other's mass)."""
    total = inv_a + inv_b
    return np.divide(1.0, total, out=np.zeros_like(total), where=total > 0.0)


def _bond_lists(pair: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Each particle's bonds as CSR (start (N + 1,), entries 2 b + side), in bond order: the
    order the bond pass sums them in, fixed whatever the thread count."""
    ends = pair.reshape(-1)  # bond b's A at 2 b, its B at 2 b + 1
    codes = np.arange(ends.shape[0], dtype=np.int64)
    order = np.argsort(ends, kind="stable")
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(ends, minlength=n), out=start[1:])
    return start, codes[order]
