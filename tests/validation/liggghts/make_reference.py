"""Regenerate tests/validation/data/liggghts_oblique_impact.csv by running LIGGGHTS.

    python tests/validation/liggghts/make_reference.py [--liggghts PATH] [--output FILE]

Runs ``oblique_impact.in`` (next to this file) once per case of :data:`CASES` in a temporary
folder and writes, for each, the inputs and the rebound velocity and spin of atom 1 (the single
sphere on the plane, or the upper sphere of a pair) after the last step. The test that reads the
file (tests/validation/test_liggghts_convention.py) imports :data:`CASES`, :func:`run_case` and
:func:`read_reference` from here, so a rerun and the stored file describe the same runs.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import io
import shutil
import subprocess
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCRIPT = HERE / "oblique_impact.in"
REFERENCE = HERE.parent / "data" / "liggghts_oblique_impact.csv"

# the sphere: glass-like bead, soft (E = 10 MPa, as DEM calibrations of seeds often are) so that
# δ/R ≈ 6 % at v_n = 1 m/s and the three convention differences are all visible
SPHERE = {"radius": 0.005, "density": 2500.0, "youngs": 1.0e7, "poisson": 0.3}
# dt = 1 µs: ~900 steps per contact (t_c ≈ 0.9 ms on the plane, 1.0 ms for the pair)
RUN = {"dt": 1.0e-6, "gap_steps": 10, "steps": 3000}
# (pair, restitution, friction, v_t, v_n): v_t/v_n below 7/2 μ (1 + e) = 1.575 sticks for part
# of the impact (where the conventions differ most), above it slides throughout
CASES = [
    (0, 0.5, 0.3, 0.2, 1.0),
    (0, 0.5, 0.3, 0.5, 1.0),
    (0, 0.5, 0.3, 1.0, 1.0),
    (0, 0.5, 0.3, 2.0, 1.0),
    (0, 0.5, 0.3, 4.0, 1.0),
    (0, 0.9, 0.3, 1.0, 1.0),
    (1, 0.5, 0.3, 0.5, 1.0),
    (1, 0.5, 0.3, 1.0, 1.0),
    (1, 0.5, 0.3, 2.0, 1.0),
]
INPUTS = ["pair", "radius", "density", "youngs", "poisson", "restitution", "friction", "vt",
          "vn", "dt", "gap_steps", "steps"]
OUTPUTS = ["vx", "vy", "vz", "wx", "wy", "wz"]


def case_inputs(case) -> dict:
    pair, restitution, friction, vt, vn = case
    return {"pair": pair, **SPHERE, "restitution": restitution, "friction": friction, "vt": vt,
            "vn": vn, **RUN}


def run_case(inputs: dict, liggghts: str = "liggghts") -> dict:
    """Run one case; returns atom 1's velocity and spin after the last step."""
    with tempfile.TemporaryDirectory() as folder:
        command = [liggghts, "-in", str(SCRIPT), "-log", "none", "-echo", "none"]
        for key in INPUTS:
            command += ["-var", key, repr(inputs[key])]
        command += ["-var", "dump", "out.dump"]
        done = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=120)
        if done.returncode != 0 or "ERROR" in done.stdout:
            raise RuntimeError(f"LIGGGHTS failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
        lines = (Path(folder) / "out.dump").read_text().splitlines()
    # the last snapshot's atom lines follow its last "ITEM: ATOMS" header
    start = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    for line in lines[start + 1:]:
        fields = line.split()
        if int(fields[0]) == 1:
            values = [float(x) for x in fields[4:10]]
            return dict(zip(OUTPUTS, values, strict=True))
    raise RuntimeError("atom 1 missing from the LIGGGHTS dump")


def liggghts_version(liggghts: str) -> str:
    done = subprocess.run([liggghts, "-h"], capture_output=True, text=True, timeout=60)
    first = (done.stdout or done.stderr).strip().splitlines()
    return first[0] if first else "unknown"


def read_reference(path: Path = REFERENCE) -> list[dict]:
    rows = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    out = []
    for row in csv.DictReader(io.StringIO("\n".join(rows))):
        out.append({k: (int(v) if k in ("pair", "gap_steps", "steps") else float(v))
                    for k, v in row.items()})
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--liggghts", default=shutil.which("liggghts") or "liggghts")
    parser.add_argument("--output", type=Path, default=REFERENCE)
    args = parser.parse_args(argv)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(INPUTS + OUTPUTS)
    for case in CASES:
        inputs = case_inputs(case)
        result = run_case(inputs, args.liggghts)
        writer.writerow([inputs[k] for k in INPUTS] + [repr(result[k]) for k in OUTPUTS])
    header = [
        "# Oblique impacts in LIGGGHTS: the reference of",
        "#   tests/validation/test_liggghts_convention.py",
        "# produced by: python tests/validation/liggghts/make_reference.py"
        f" ({datetime.date.today()})",
        f"# with: {liggghts_version(args.liggghts)} (Debian package liggghts 3.8.0)",
        "# input script: tests/validation/liggghts/oblique_impact.in (model hertz, tangential",
        "#   history; no gravity; the plane z = 0 stiff, E = 1e30 Pa; velocity Verlet, nve/sphere)",
        "# pair 0: one sphere onto the plane at (vt, 0, -vn); pair 1: two identical spheres,",
        "#   relative velocity (vt, 0, -vn) in the centre-of-mass frame, atom 1 the upper one",
        "# units SI; outputs: velocity (m/s) and spin (rad/s) of atom 1 after the last step",
    ]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text("\n".join(header) + "\n" + buffer.getvalue())
    print(f"wrote {args.output} ({len(CASES)} cases)")


if __name__ == "__main__":
    main()
