"""Measurements on a simulation's particles and walls. Each function's docstring states its
method; all take plain arrays (``sim.particles.position`` ...) so they also serve saved frames.

- :func:`angle_of_repose` — static heap, free-surface line fits on both sides;
  :func:`drum_surface_angle` — dynamic angle in a rotating drum;
- :func:`mass_flow_rate` — steady discharge rate from cumulative mass (an outlet's history),
  :func:`fit_beverloo` — Beverloo's C, k (and free exponent) from several orifices;
- :func:`packing` / :func:`bulk_density` / :func:`porosity` — in a region;
- :func:`lacey_index` — mixing of two labelled species;
- :func:`velocity_field`, :func:`solid_fraction_field` — on a grid;
- :func:`draft_statistics` — draft, vertical force and power of a tool from its wall history.

Clumps: :func:`packing`, :func:`angle_of_repose` and :func:`lacey_index` take ``body=``
(``sim.particles.body``) and then count grains — a clump once, with its union's volume and its
clump's mass (:func:`grains`). The frame-series measurements below count clumps when given the
clump frames, ``run.body_frames`` (``bodies.pvd``: one point per clump at its centre of mass,
with its mass), and member spheres when given ``run.frames``.

From a run's frames (``granum.open_run(folder)``, or any particle frames):

- :func:`plane_mass_flow` / :func:`plane_crossings` — mass through a plane per frame interval,
  :func:`region_mass_flow` — mass in, into and out of a region;
- :func:`residence_times` — entry and exit of every visit to a region;
- :func:`tracks` — chosen particles' positions and velocities over frames;
- :func:`seed_spacing` / :func:`spacing_uniformity` — planter seed spacing: CV and the
  ISO 7256-1 / Kachman & Smith indices.
"""

from .crossing import (
    Crossings,
    PlaneFlow,
    RegionFlow,
    plane_crossings,
    plane_mass_flow,
    region_mass_flow,
)
from .density import PackingResult, bulk_density, packing, porosity
from .fields import Grid, solid_fraction_field, velocity_field
from .flow import (
    FlowResult,
    beverloo_rate,
    fit_beverloo,
    instantaneous_flow_rate,
    mass_flow_rate,
)
from .grains import Grains, grains
from .mixing import LaceyResult, lacey_index
from .repose import ReposeResult, angle_of_repose, drum_surface_angle
from .residence import ResidenceResult, residence_times
from .spacing import SpacingResult, seed_spacing, spacing_uniformity, spacings_along
from .tools import ForceStatistics, draft_statistics
from .tracks import Tracks, tracks

__all__ = ["angle_of_repose", "drum_surface_angle", "ReposeResult", "mass_flow_rate",
           "instantaneous_flow_rate", "beverloo_rate", "fit_beverloo", "FlowResult", "packing",
           "bulk_density", "porosity", "PackingResult", "lacey_index", "LaceyResult",
           "velocity_field", "solid_fraction_field", "Grid", "draft_statistics",
           "ForceStatistics", "grains", "Grains"]
__all__ += ["plane_mass_flow", "plane_crossings", "region_mass_flow", "PlaneFlow", "Crossings",
            "RegionFlow", "residence_times", "ResidenceResult", "tracks", "Tracks",
            "seed_spacing", "spacing_uniformity", "spacings_along", "SpacingResult"]
