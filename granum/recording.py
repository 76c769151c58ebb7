"""Recording of the calls that add particles, and of the arguments walls, motions, regions,
factories and outlets were made with, so a Simulation can be written back as a case.

``@records`` on a Simulation method appends ``(method name, bound arguments)`` to
``simulation.particle_sources`` after the call succeeds. Only the outermost recorded call counts
(``fill_random`` calls ``add_particles``: one record, the fill). Arrays are copied so later
changes do not alter the record. :func:`granum.case.simulation_to_case` turns the records into
``particles`` entries.
"""

from __future__ import annotations

import functools
import inspect

import numpy as np


def records(method):
    signature = inspect.signature(method)

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        outermost = not self.__dict__.get("_recording", False)
        self._recording = True
        try:
            result = method(self, *args, **kwargs)
        finally:
            if outermost:
                self._recording = False
        if outermost:
            bound = signature.bind(self, *args, **kwargs)
            bound.apply_defaults()
            arguments = {name: (np.array(value, copy=True) if isinstance(value, np.ndarray)
                                else value)
                         for name, value in bound.arguments.items() if name != "self"}
            self.__dict__.setdefault("particle_sources", []).append((method.__name__, arguments))
        return result

    return wrapper


def given_arguments(function, args, kwargs) -> dict:
    """The arguments of a call by name, as given (defaults left out, ``self`` dropped, arrays
    copied)."""
    bound = inspect.signature(function).bind(*args, **kwargs)
    return {name: (np.array(value, copy=True) if isinstance(value, np.ndarray) else value)
            for name, value in bound.arguments.items() if name != "self"}


def keeps_arguments(init):
    """``__init__`` decorator: ``self.arguments`` holds the arguments the object was made with
    (of the outermost constructor when a subclass calls its parent's), so
    :func:`granum.case.simulation_to_case` writes back exactly what built it — a normalised axis
    or an rpm turned into rad/s would not rebuild the same numbers."""

    @functools.wraps(init)
    def wrapper(self, *args, **kwargs):
        if "arguments" not in self.__dict__:
            self.arguments = given_arguments(init, (self, *args), kwargs)
        init(self, *args, **kwargs)

    return wrapper
