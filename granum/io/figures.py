"""Global figures of a simulation at its current step (CSV series, summary.json)."""

from __future__ import annotations

import numpy as np


def mass_in_domain(simulation) -> float:
    """Mass (kg) of the particles whose centre lies inside the simulation domain."""
    s = simulation.particles
    if len(s) == 0:
        return 0.0
    return float(s.mass[simulation.domain.contains(s.position)].sum())


def wall_label(index: int, wall) -> str:
    """The prefix of a wall's columns and keys (``hopper`` → ``hopper_force_x``): its label,
    else ``wall<index>_<kind>`` (:meth:`granum.walls.base.Wall.output_name`)."""
    if hasattr(wall, "output_name"):
        return wall.output_name(index)
    return f"wall{index}_{getattr(wall, 'name', 'wall') or 'wall'}"


def global_figures(simulation) -> dict:
    """Time, step, energies (J), contact count, particle count, mass in the domain (kg), the
    bonds' breakage count and strain energy (J) where the case has bonds
    (:mod:`granum.io.bond_output`) and each wall's force (N) and torque (N·m)."""
    from .bond_output import bond_figures

    out = {
        "time": float(simulation.time),
        "step": int(simulation.step),
        "particles": len(simulation.particles),
        "kinetic_energy": simulation.kinetic_energy,
        "rotational_energy": simulation.rotational_energy,
        "potential_energy": simulation.potential_energy,
        "contact_count": simulation.contact_count,
        "mass_in_domain": mass_in_domain(simulation),
        **bond_figures(simulation),
    }
    for index, wall in enumerate(simulation.walls):
        label = wall_label(index, wall)
        force = np.asarray(wall.force, dtype=float)
        torque = np.asarray(wall.torque, dtype=float)
        for axis, name in enumerate("xyz"):
            out[f"{label}_force_{name}"] = float(force[axis])
        for axis, name in enumerate("xyz"):
            out[f"{label}_torque_{name}"] = float(torque[axis])
    return out
