"""Validation: Beverloo's law for a flat-bottomed hopper (Beverloo, Leniger & van de Velde
1961, Chem. Eng. Sci. 15:260).

Runs the discharge of ``examples/hopper_discharge.py`` in a wide silo (220 mm, 120 mm of 4 mm
glass beads, about 58,000) for four orifice diameters from 6 to 18 bead diameters (24 to
72 mm; the silo at least three orifices wide, as Beverloo's law holds away from the silo
wall), with glass-bead friction 0.3, measures each steady mass flow rate (a line through the
cumulative discharged mass, checked for linearity: r² close to 1) and fits

    W = C ρ_b √g (D₀ - k d)^n

first with n = 5/2 (giving C and k, which Beverloo et al. found at C ≈ 0.55–0.65 and
k ≈ 1.3–2.9 for their seeds and sands), then with n free. Prints the figures and writes
out/examples/beverloo/summary.json and the hopper plot.

    python examples/beverloo.py               # about 20 minutes on 2 cores
"""

from __future__ import annotations

import json
import sys

try:
    from . import _common, hopper_discharge
except ImportError:  # run as a script
    import _common
    import hopper_discharge

ORIFICES = (24e-3, 40e-3, 56e-3, 72e-3)
PUBLISHED = {"C": (0.55, 0.65), "k": (1.3, 2.9)}


SILO_DIAMETER = 0.22
SILO_HEIGHT = 0.15
FILL_HEIGHT = 0.12
FRICTION = 0.3


def validate(args, orifices=ORIFICES, duration=0.5):
    hopper_discharge.SILO_DIAMETER = SILO_DIAMETER
    hopper_discharge.SILO_HEIGHT = SILO_HEIGHT
    hopper_discharge.FILL_HEIGHT = FILL_HEIGHT
    results, fit = hopper_discharge.sweep(orifices, args, duration=duration, friction=FRICTION)
    report = {"orifices_mm": [o * 1e3 for o in orifices],
              "rates_g_per_s": [r["rate"] * 1e3 for r in results],
              "r_squared": [r["r_squared"] for r in results],
              "bulk_density": [r["bulk_density"] for r in results],
              "silo_diameter_mm": SILO_DIAMETER * 1e3, "friction": FRICTION,
              "C": fit["C"], "k": fit["k"], "exponent": fit["n"],
              "published": PUBLISHED}
    return report, results, fit


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv)
    out = _common.output_folder(args, "beverloo")
    if args.steps is not None:  # smoke test: one orifice, a few steps
        hopper_discharge.discharge(ORIFICES[0], args)
        return None
    report, results, fit = validate(args)
    (out / "summary.json").write_text(json.dumps(report, indent=2, default=float))
    if not args.no_plot:
        hopper_discharge.plot(results, fit, out / "beverloo.png")
    print(f"C = {report['C']:.3f} (Beverloo: 0.55–0.65), k = {report['k']:.2f} (1.3–2.9), "
          f"free exponent n = {report['exponent']:.2f} (5/2)")
    print("r² of the steady discharges:", ", ".join(f"{r:.4f}" for r in report["r_squared"]))
    return report


if __name__ == "__main__":
    main(sys.argv[1:])
