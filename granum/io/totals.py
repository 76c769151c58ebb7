"""Factory and outlet totals: what was inserted and what passed out, as figures.

Per factory ``factoryK``: particles and mass inserted so far (``factoryK_inserted``,
``factoryK_inserted_mass``); per outlet ``outletK``: particles and mass removed so far
(``outletK_removed``, ``outletK_removed_mass``). The rates between two rows of series.csv
(``factoryK_insertion_rate``, ``factoryK_mass_rate``, ``outletK_mass_flow``) are differences
of those totals over the time between the rows (:func:`rates`).

summary.json gets the totals per factory and outlet (:func:`summary_entries`) and, per outlet,
a mean discharge rate: the slope of a least-squares line through the outlet's cumulative removed
mass at each of its checks, over the samples between 20 % and 80 % of the final removed mass
(:func:`granum.analysis.mass_flow_rate`: the start-up and the emptying tail, when the heap above
the orifice runs out, are left out).
"""

from __future__ import annotations

import math

#: the steady window of the fitted discharge rate (fractions of the final removed mass)
STEADY = (0.2, 0.8)


def totals(simulation) -> dict:
    """Cumulative counts and masses of every factory and outlet, in case order."""
    out = {}
    for k, factory in enumerate(getattr(simulation, "_factories", [])):
        out[f"factory{k}_inserted"] = int(factory.inserted)
        out[f"factory{k}_inserted_mass"] = float(factory.inserted_mass)
    for k, outlet in enumerate(getattr(simulation, "_outlets", [])):
        out[f"outlet{k}_removed"] = int(outlet.count)
        out[f"outlet{k}_removed_mass"] = float(outlet.mass)
    return out


#: rate column: (the total it differentiates)
RATE_OF = {"_insertion_rate": "_inserted", "_mass_rate": "_inserted_mass",
           "_mass_flow": "_removed_mass"}


def rate_columns(simulation) -> list[str]:
    names = []
    for k in range(len(getattr(simulation, "_factories", []))):
        names += [f"factory{k}_insertion_rate", f"factory{k}_mass_rate"]
    for k in range(len(getattr(simulation, "_outlets", []))):
        names.append(f"outlet{k}_mass_flow")
    return names


def rates(now: dict, before: dict | None) -> dict:
    """Rate columns between two rows (``time`` and the totals of :func:`totals`); 0 for the
    first row or rows at the same time."""
    out = {}
    span = 0.0 if before is None else now["time"] - before["time"]
    for name in now:
        for ending, total in RATE_OF.items():
            if name.endswith(total):  # "_inserted" does not end "_inserted_mass"
                column = name[: -len(total)] + ending
                out[column] = ((float(now[name]) - float(before[name])) / span
                               if span > 0 and name in before else 0.0)
    return out


def summary_entries(simulation) -> dict:
    """``{"factories": [...], "outlets": [...]}`` for summary.json."""
    from ..analysis.flow import mass_flow_rate
    from ..errors import ConfigurationError

    factories = [{"index": k, "inserted": int(f.inserted),
                  "inserted_mass": float(f.inserted_mass)}
                 for k, f in enumerate(getattr(simulation, "_factories", []))]
    outlets = []
    for k, outlet in enumerate(getattr(simulation, "_outlets", [])):
        entry = {"index": k, "removed": int(outlet.count), "removed_mass": float(outlet.mass),
                 "mean_discharge_rate": None}
        history = outlet.history
        try:
            fit = mass_flow_rate(history["time"], history["mass"], STEADY)
        except ConfigurationError:  # fewer than 3 samples in the steady window
            fit = None
        if fit is not None and fit.samples:
            entry.update(mean_discharge_rate=fit.rate,
                         discharge_fit_r_squared=(None if math.isnan(fit.r_squared)
                                                  else fit.r_squared),
                         discharge_fit_start=fit.window[0], discharge_fit_end=fit.window[1],
                         discharge_fit_samples=fit.samples)
        outlets.append(entry)
    return {"factories": factories, "outlets": outlets}
