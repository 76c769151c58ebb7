"""Is the stepping kernel compiled already? What a run says before a long first compile.

A case's contact laws are composed into one generated kernel module (``compose.compile_models``)
in the cache folder (``$GRANUM_CACHE_DIR`` or ``~/.cache/granum/kernels``) under a name hashed
from its source; Numba's ``cache=True`` keeps the machine code next to it in ``__pycache__`` as
``<module>.<function>-<line>.pyXY.nbi`` (index) and ``.nbc`` (code) files. A kernel whose
``advance`` has no index file there has never been compiled on this machine: its first run spends
tens of seconds compiling before the first step, which looks like a hang unless it is said.

The usual time: a cold compile of hertz + mindlin, the default laws, on the 2-core development
machine (Numba 0.68, Python 3.11) from empty caches (benchmarks/compile_time.py, quiet machine):
30 s to prepare and step, of which the pair loop is ~10 s (70 s and ~37 s before the laws were
inlined by LLVM and absent features pruned, granum.models.contact.compose.Features); a second
law combination in the same process then adds 14 s (42 s before; before the phase split
~77 s), since the law-independent phases
(integration, clump update, wall poses, checks: granum.kernels.integrate, generated once as
``granum_phases_<hash>`` beside the kernels), the neighbour and mesh kernels compile once, and
only the pair loop and the step driver are compiled per law combination. Loading the kernels
from the cache takes about 0.5 s. The last cold compile measured here is kept in
``compile_seconds.json`` in the cache folder, and quoted instead when there is one; a compile of a
law kernel alone (its phases cached already: ~14 s) is kept apart, in
``compile_seconds_laws.json``, and quoted for the next such compile.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .io import atomic

#: seconds of a cold compile of the default laws on the (loaded) development machine (see above)
USUAL_COMPILE_SECONDS = 30.0
#: seconds of a law combination's own kernel when the law-independent phases are cached already
USUAL_LAW_SECONDS = 14.0
MEMORY_FILE = "compile_seconds.json"
#: the same memory for a compile of the law kernel alone (the phases were cached)
LAW_MEMORY_FILE = "compile_seconds_laws.json"


def kernel_cached(module) -> bool:
    """Whether the generated kernel ``module``'s stepping function has machine code cached."""
    # Numba's own cache object knows where the index lives: beside the module, or under
    # $NUMBA_CACHE_DIR when that is set (a glob of __pycache__ missed the latter and announced
    # a compile on every run)
    return _machine_code_cached(module, "advance")


def phases_cached(module) -> bool:
    """Whether the law-independent phases that ``module`` imports (its generated phases module,
    granum.models.contact.compose.phases_module) have machine code cached: then a compile of
    ``module`` is of its law kernel alone, about half a cold start."""
    return _machine_code_cached(sys.modules[module.total_loads.py_func.__module__],
                                "total_loads")


def _machine_code_cached(module, name: str) -> bool:
    """Whether ``module``'s compiled function ``name`` has an index file in Numba's cache."""
    try:
        return Path(getattr(module, name)._cache._cache_file._index_path).exists()
    except AttributeError:  # another Numba layout: look beside the module
        path = Path(module.__file__)
        return any((path.parent / "__pycache__").glob(f"{path.stem}.{name}-*.nbi"))


def usual_seconds(folder: Path | None = None, laws_only: bool = False) -> tuple[float, str]:
    """(seconds, where the figure comes from) of a cold compile on this machine — of
    everything, or (``laws_only``) of a law kernel whose phases are cached."""
    try:
        data = json.loads((_folder(folder) / _memory(laws_only)).read_text())
        return float(data["seconds"]), "the last such compile on this machine"
    except (OSError, ValueError, KeyError, TypeError):
        return (USUAL_LAW_SECONDS if laws_only else USUAL_COMPILE_SECONDS,
                "measured on a 2-core machine")


def _memory(laws_only: bool) -> str:
    return LAW_MEMORY_FILE if laws_only else MEMORY_FILE


def remember(seconds: float, laws: str, folder: Path | None = None,
             laws_only: bool = False) -> None:
    """Keep the duration of a cold compile for the next notice (best effort)."""
    try:
        atomic.write_text(_folder(folder) / _memory(laws_only),
                          json.dumps({"seconds": round(float(seconds), 1), "laws": laws}) + "\n")
    except OSError:  # a read-only cache folder: the measured default is quoted instead
        pass


def kernels_ready(simulation, seconds: float, stream) -> None:
    """After a compile the notice announced: keep its duration for the next notice of the
    same kind (everything, or the law kernel alone: :func:`compile_notice` noted which) and say
    the kernels are ready (granum run and ``Simulation.run(progress=...)`` alike)."""
    remember(seconds, laws(simulation), laws_only=getattr(simulation, "_law_kernel_only", False))
    stream.write(f"granum: kernels ready ({seconds:.0f} s)\n")
    stream.flush()


def _folder(folder):
    if folder is not None:
        return Path(folder)
    from .models.contact.compose import cache_folder

    return cache_folder()


def laws(simulation) -> str:
    """The law combinations a simulation's kernel holds, e.g. ``hertz + mindlin``."""
    names = [simulation.contact.describe()]
    for interaction in getattr(simulation, "_interactions", {}).values():
        if interaction.contact is not None:
            text = interaction.contact.describe()
            if text not in names:
                names.append(text)
    return "; ".join(names)


def compile_notice(simulation) -> str | None:
    """The line to print before preparing ``simulation`` when its kernel is not compiled yet,
    else None (also when the kernel cannot be looked up: preparing will say why)."""
    from .errors import GranumError

    try:
        module = simulation._pair_models()[0]
    except (GranumError, ValueError):
        return None
    if kernel_cached(module):
        return None
    laws_only = phases_cached(module)
    simulation._law_kernel_only = laws_only  # which memory kernels_ready updates
    seconds, source = usual_seconds(laws_only=laws_only)
    return (f"compiling the contact kernels for {laws(simulation)} (not in the cache "
            f"{Path(module.__file__).parent}); this takes about {seconds:.0f} s ({source}), "
            "once per law combination and granum version")
