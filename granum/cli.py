"""The ``granum`` command.

::

    granum run CASE [--out DIR] [--threads N] [--resume | --overwrite] [--progress bar|log|none]
    granum info CASE [--threads N]
    granum check CASE
    granum view RUN_FOLDER [--port P] [--no-browser]

``granum run`` refuses an output folder that holds an earlier run's files (a checkpoint,
summary.json, frames, series.csv) unless given ``--resume`` (continue that run from its
checkpoint) or ``--overwrite`` (delete granum's own files of that run first — never other
files — and start afresh); the refusal says how to resume. SIGINT (Ctrl-C) and SIGTERM (how
batch schedulers stop a job) stop the run at the next chunk boundary with a final checkpoint
and the resume command; the same signal again stops at once, leaving the last checkpoint.

Exit status: 0 done; 1 a run failed (output not writable, disk full, bad checkpoint, unstable
state); 2 the case is invalid or the command line is wrong (``check`` also for what ``run`` would
refuse before its first step), including an occupied output folder without --resume or
--overwrite (nothing was run or changed); 130 stopped by SIGINT, 143 by SIGTERM (128 + the signal
number, the shell's convention; a checkpoint was written and the message says how to resume — or,
after a second signal, the last checkpoint is intact).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

EXIT_FAILED = 1
EXIT_INVALID = 2
EXIT_INTERRUPTED = 130  # SIGINT; SIGTERM gives 143: 128 + the signal number


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="granum", description="granum — Discrete Element Method for agricultural "
                                   "engineering. Run, inspect or validate a case file.")
    parser.add_argument("--version", action="version", version=f"granum {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser("run", help="run a case, writing outputs, checkpoint and "
                                          "summary.json")
    run.add_argument("case", help="case file (YAML)")
    run.add_argument("--out", help="output folder (default: out/<case name>)")
    run.add_argument("--threads", type=int, help="Numba threads (overrides the case)")
    again = run.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true",
                       help="continue from the checkpoint in the output folder")
    again.add_argument("--overwrite", action="store_true",
                       help="replace an earlier run in the output folder (deletes granum's "
                            "own files there first, nothing else)")
    run.add_argument("--progress", choices=("auto", "bar", "log", "none"), default="auto",
                     help="progress display (default: a bar on a terminal, log lines "
                          "otherwise)")
    info = commands.add_parser("info", help="particle count, materials, pair properties, time "
                                            "step, memory and output estimates")
    info.add_argument("case", help="case file (YAML)")
    info.add_argument("--threads", type=int, help="Numba threads (overrides the case)")
    check = commands.add_parser("check", help="validate a case file without running it")
    check.add_argument("case", help="case file (YAML)")
    view = commands.add_parser("view", help="show a run (finished or in progress) in a web "
                                            "browser: particles, walls, time series")
    view.add_argument("folder", metavar="RUN_FOLDER", help="a run's output folder")
    view.add_argument("--port", type=int, default=8765,
                      help="local port to serve on (default 8765; 0: any free port)")
    view.add_argument("--no-browser", action="store_true",
                      help="only print the address, do not open a browser")
    return parser


def _error(message: str) -> None:
    sys.stderr.write(f"granum: error: {message}\n")


def default_out(case: str) -> Path:
    return Path("out") / Path(case).stem


def check_case(case):
    """What ``granum check`` checks, raising what ``granum run`` would raise before its first
    step: the schema, then building the case (meshes, fills), then every check of
    ``Simulation.validate`` over the case's run length, without compiling the stepping
    kernel. Returns the validated spec."""
    from .case import build_simulation, validate_case

    spec = validate_case(case)
    simulation = build_simulation(case)
    simulation.validate(**(simulation.run_length or {}))
    return spec


def cmd_check(args) -> int:
    from .case import CaseError, case_particle_count
    from .errors import GranumError

    try:
        spec = check_case(args.case)
    except CaseError:
        raise
    except GranumError as error:  # the case parses but run would refuse it: invalid too
        _error(str(error))
        return EXIT_INVALID
    particles = case_particle_count(spec)
    print(f"{args.case}: valid ({len(spec.materials)} materials, {len(spec.walls)} wall "
          f"entries, {len(spec.particles)} particle entries"
          + (f", ≥ {particles} particles" if particles else "") + ")")
    return 0


def _pair_rows(sim):
    from .materials import PairInput

    state = sim.particles
    used = sorted(set(state.material.tolist()))
    wall_materials = sorted({sim._material_index(w.material) for w in sim.walls})
    rows = []
    seen = set()
    for a in used:
        for b in sorted(set(used) | set(wall_materials)):
            key = tuple(sorted((a, b)))
            if key in seen:
                continue
            seen.add(key)
            interaction = sim.interaction(a, b)
            pair = PairInput(sim.materials[a], sim.materials[b], interaction)
            model = interaction.contact or sim.contact
            rows.append((f"{sim.materials[a].name}–{sim.materials[b].name}", pair.youngs_eff,
                         pair.shear_eff, interaction.restitution, interaction.friction,
                         interaction.rolling_friction, model.describe()))
    return rows


def _bytes(count: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if count < 1000 or unit == "TB":
            return f"{count:.3g} {unit}"
        count /= 1000.0
    return f"{count:.3g} TB"  # pragma: no cover


def memory_estimate(sim, threads: int, neighbors_per_particle: float = 7.0) -> dict:
    """Bytes the run will hold (:func:`granum.memory.run_bytes`: a dense bed, about 7
    neighbours per particle in the half list; each wall near a third of the particles)."""
    from .memory import run_bytes

    slots = max(1, sum(len(part.history) for part in sim.contact.parts()))
    for interaction in sim._interactions.values():
        if interaction.contact is not None:
            slots = max(slots, interaction.contact.history_size())
    return run_bytes(len(sim.particles), threads, slots, len(sim.walls), neighbors_per_particle)


def output_estimate(sim, steps: int, dt: float) -> list[tuple[str, int, float]]:
    """``(writer, files, bytes)`` per writer; particle and wall frames are measured by writing
    one of each to a temporary folder, the rest estimated."""
    from .io import ContactVTK, ParticleVTK, SeriesCSV, WallVTK
    from .io.checkpoint import Checkpoint

    out = []
    n = len(sim.particles)
    with tempfile.TemporaryDirectory() as folder:
        for writer in getattr(sim, "outputs", []):
            frames = steps // writer.interval(dt) + 2
            if isinstance(writer, (ParticleVTK, WallVTK)):
                probe = type(writer)(every_steps=1)
                probe.start(sim, Path(folder) / type(writer).__name__)
                probe.write(sim)
                size = sum(p.stat().st_size for p in Path(probe.directory).rglob("*.vtu"))
                out.append((writer.type, frames, frames * size))
            elif isinstance(writer, ContactVTK):
                out.append((writer.type, frames, frames * (n * 3.5 * 40 + n * 24)))
            elif isinstance(writer, SeriesCSV):
                columns = 8 + 6 * len(sim.walls)
                out.append((writer.type, 1, frames * columns * 20))
            elif isinstance(writer, Checkpoint):
                out.append((writer.type, 1, memory_estimate(sim, 1)["total"]))
    return out


def cmd_info(args) -> int:
    import numba

    from .case import case_hash, case_memory_estimate, validate_case
    from .memory import available_bytes
    from .simulation import Simulation

    spec = validate_case(args.case)  # refuses a case whose run would not fit in memory
    if args.threads is not None:
        spec = spec.model_copy(update={"threads": args.threads})
    early = case_memory_estimate(spec)
    available = available_bytes()
    print(f"estimate before building: {early['count']} particles (particles entries and "
          f"factory totals), memory about {_bytes(early['total'])}"
          + (f" of {_bytes(available)} available" if available is not None else ""))
    sim = Simulation.from_case(args.case) if args.threads is None else _from_case(
        args.case, args.threads)
    threads = sim.threads or numba.get_num_threads()
    state = sim.particles
    print(f"case: {args.case}  (hash {case_hash(sim.case)[:12]})")
    counts = {m.name: int((state.material == i).sum()) for i, m in enumerate(sim.materials)}
    print(f"particles: {len(state)}  (" + ", ".join(f"{k}: {v}" for k, v in counts.items()
                                                    if v) + ")")
    if len(state):
        print(f"radius: {state.radius.min():.4g}–{state.radius.max():.4g} m, total mass "
              f"{state.mass.sum():.4g} kg")
    print(f"walls: {len(sim.walls)}   threads: {threads}   integrator: {sim.integrator}")
    print("materials:")
    for m in sim.materials:
        print(f"  {m.name:<12} density {m.density:g} kg/m³  E {m.youngs_modulus:.4g} Pa  "
              f"ν {m.poisson_ratio:g}  G {m.shear_modulus:.4g} Pa")
    print("pairs (E*, G*, restitution, friction, rolling friction, contact model):")
    for name, e, g, rest, mu, mur, model in _pair_rows(sim):
        print(f"  {name:<20} E* {e:.4g} Pa  G* {g:.4g} Pa  e {rest:g}  μ {mu:g}  μr {mur:g}  "
              f"{model}")
    if not len(state):
        print("time step: no particles, so no Rayleigh time step")
        return 0
    report = sim.time_step_report()
    dt = report["dt"]
    print(f"time step: Rayleigh {report['rayleigh_time_step']:.4g} s, dt {dt:.4g} s "
          f"({report['dt_over_rayleigh']:.2f} × Rayleigh); Hertz contact time "
          f"{report['hertz_contact_time']:.4g} s at {report['expected_impact_speed']:.3g} m/s "
          f"= {report['steps_per_contact']:.1f} steps per contact")
    run = getattr(sim, "run_length", None)
    steps = 0
    if run:
        steps = run["steps"] if "steps" in run else int(round(run["until"] / dt))
        print(f"run: {steps} steps = {steps * dt:.4g} s simulated, "
              f"{steps * len(state):.3g} particle-steps")
    memory = memory_estimate(sim, threads)
    print(f"memory: about {_bytes(memory['total'])} (particles {_bytes(memory['particles'])}, "
          f"neighbour list {_bytes(memory['neighbor_list'])}, per-thread buffers "
          f"{_bytes(memory['thread_buffers'])}, wall contacts "
          f"{_bytes(memory['wall_contacts'])}; dense-bed estimate)")
    if run and getattr(sim, "outputs", []):
        rows = output_estimate(sim, steps, dt)
        total = sum(r[2] for r in rows)
        print(f"output: about {_bytes(total)} in all")
        for kind, files, size in rows:
            print(f"  {kind:<14} {files:>6} file{'s' if files != 1 else ' '}  {_bytes(size)}")
    return 0


def _from_case(case, threads):
    from .case import build_simulation

    return build_simulation(case, threads=threads)


def cmd_run(args) -> int:
    from .runner import Runner

    sim = _from_case(args.case, args.threads)
    out = Path(args.out) if args.out else default_out(args.case)
    if not getattr(sim, "run_length", None):
        from .case import CaseError, Issue

        raise CaseError([Issue("run", "required key is missing: {steps: N} or {until: T} "
                                      "to run the case")], args.case)
    progress = None if args.progress == "none" else args.progress
    print(f"granum: running {args.case}: {len(sim.particles)} particles, output to {out}",
          file=sys.stderr)
    summary = Runner(sim, out, progress=progress, case_path=args.case,
                     overwrite=args.overwrite).run(resume=args.resume)
    rate = summary["particle_steps_per_second"]
    print(f"granum: done: step {summary['final']['step']}, t = {summary['final']['time']:.4g} "
          f"s, {summary['wall_seconds']:.1f} s wall, {rate:.3g} particle-steps/s",
          file=sys.stderr)
    print(f"Output in {out}/:")
    for name in summary["files"]:
        print(f"  {out / name}")
    pvd = [name for name in summary["files"] if name.endswith(".pvd")]
    if pvd:
        print("Open in ParaView: paraview " + " ".join(str(out / p) for p in pvd))
        print("  (particles: Filters → Glyph, Glyph Type Sphere, Scale Array radius, "
              "Scale Factor 2; press Play for the time series)")
    return 0


def cmd_view(args) -> int:
    from .errors import ConfigurationError
    from .viewer import serve

    try:
        serve(args.folder, port=args.port, open_browser=not args.no_browser)
    except ConfigurationError as error:  # no such folder, port taken: the command line
        _error(str(error))
        return EXIT_INVALID
    return 0


def main(argv: list[str] | None = None) -> int:
    from .case import CaseError
    from .errors import GranumError
    from .io.run_folder import OccupiedFolderError
    from .runner import Interrupted

    args = _parser().parse_args(argv)
    commands = {"run": cmd_run, "info": cmd_info, "check": cmd_check, "view": cmd_view}
    try:
        return commands[args.command](args)
    except CaseError as error:
        _error(str(error))
        return EXIT_INVALID
    except Interrupted as error:
        sys.stderr.write(f"granum: {error}\n")
        return 128 + error.signal_number
    except OccupiedFolderError as error:
        _error(str(error))
        return EXIT_INVALID
    except GranumError as error:
        _error(str(error))
        return EXIT_FAILED
    except KeyboardInterrupt as error:
        sys.stderr.write("granum: stopped at once (second signal); the last checkpoint written "
                         "is intact\n")
        number = getattr(error, "signal_number", None)  # runner.StoppedAtOnce
        return EXIT_INTERRUPTED if number is None else 128 + number


if __name__ == "__main__":
    raise SystemExit(main())
