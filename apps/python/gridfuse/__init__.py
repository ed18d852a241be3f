"""GridFuse from Python: run mapping sessions, read their maps as NumPy arrays, run designs.

This package is built for Debian's own Python 3 (``/usr/bin/python3``), whose ``python3-numpy``
it uses; see docs/python.md. A session is the same object the ``gridfuse`` command runs::

    import gridfuse
    s = gridfuse.Session("configs/thesis_lab.yaml", overrides={"session.end": {"cycles": 5}})
    while s.step():
        print(s.cycle, (s.global_map("OR") > 0).sum())
    s.write("out/lab")

Maps are 2-D arrays indexed ``[i, j]``: ``i`` (rows) along the map frame's X axis, ``j``
(columns) along Y, cell ``(i, j)`` covering X in [x0 + c*i, x0 + c*(i+1)) cm and Y in
[y0 + c*j, y0 + c*(j+1)) cm, where ``(x0, y0)`` and ``c`` are ``geometry(name)["origin_cm"]`` and
``["cell_cm"]``. Decision grids are ``int32`` evidence grids: ``n > 0`` occupied (the count of
the thesis's algorithms), ``-1`` free, ``0`` unknown.

Errors are raised as :class:`Error` (a ``RuntimeError``) or one of its kinds, with the message
the command line prints (``file:line:col: key.path: what is wrong`` for configuration errors).
"""

from __future__ import annotations

import csv
import io
import json
import os
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

from . import _core
from ._core import ConfigError, DataError, Error, PluginError, PluginLoadError

__all__ = [
    "ConfigError",
    "DataError",
    "Error",
    "PluginError",
    "PluginLoadError",
    "Session",
    "evaluate",
    "plugins",
]
__version__ = _core.__version__

PathLike = Union[str, "os.PathLike[str]"]


def _paths(plugin_path: Union[None, PathLike, Iterable[PathLike]]) -> list:
    if plugin_path is None:
        return []
    if isinstance(plugin_path, (str, os.PathLike)):
        return [os.fspath(plugin_path)]
    return [os.fspath(p) for p in plugin_path]


def _overrides(overrides: Optional[Mapping[str, Any]]) -> list:
    """``{"session.end": {"cycles": 5}}`` as the CLI's ``--set key.path=value`` strings."""
    if not overrides:
        return []
    out = []
    for key, value in overrides.items():
        # JSON is YAML: numbers, booleans, lists and maps keep their types; plain text stays
        # unquoted so that it reads exactly as on the command line.
        text = value if isinstance(value, str) else json.dumps(value)
        out.append(f"{key}={text}")
    return out


def plugins(plugin_path: Union[None, PathLike, Iterable[PathLike]] = None) -> list:
    """Every plugin found (as ``gridfuse plugins --json``): dicts with ``name``, ``kind``
    (``driver``, ``logical-sensor``, ``fusion``), ``version``, ``summary``, ``file`` and
    ``params`` (name, type, unit, default, description, and min / max / choices where set).

    ``plugin_path``: extra folders searched first, then ``GRIDFUSE_PLUGIN_PATH``, then the
    shipped plugins.
    """
    return json.loads(_core.plugins_json(_paths(plugin_path)))["plugins"]


class Session:
    """A configured session: plugins loaded, configured and wired as ``gridfuse run`` does.

    ``config_path``: the session file. ``seed`` replaces ``session.seed``. ``overrides`` maps key
    paths to values like ``--set`` (``{"session.end": {"cycles": 5}}``,
    ``{"fusion[AdpWA1].params.smoothing": "exponential"}``, or a whole ``"fusion"`` list of
    dicts). ``plugin_path`` adds plugin folders (searched first). ``strict`` turns recoverable
    input problems (bad log lines) into errors; ``progress`` prints the CLI's progress line.
    ``threads`` spreads each cycle's independent parts and the writing of outputs over that many
    threads, like ``gridfuse run --threads`` (0: one per core); the results do not depend on it.

    The same file, seed and overrides give byte-identical outputs to ``gridfuse run``. While C++
    runs cycles the GIL is released, so other Python threads keep running.
    """

    def __init__(
        self,
        config_path: PathLike,
        seed: Optional[int] = None,
        overrides: Optional[Mapping[str, Any]] = None,
        plugin_path: Union[None, PathLike, Iterable[PathLike]] = None,
        strict: bool = False,
        progress: bool = False,
        threads: int = 1,
    ) -> None:
        self._s = _core.Session(
            os.fspath(config_path), seed, _overrides(overrides), _paths(plugin_path), strict,
            progress, threads)

    def step(self) -> bool:
        """Runs up to the end of the next fusion cycle. Returns True when a cycle ran, False when
        the session had already ended (end condition met or input exhausted)."""
        return self._s.step()

    def run(self) -> "Session":
        """Runs the remaining cycles (Ctrl-C stops between cycles). Returns the session."""
        self._s.run()
        return self

    @property
    def name(self) -> str:
        """``session.name``."""
        return self._s.name

    @property
    def seed(self) -> int:
        """The session seed in use."""
        return self._s.seed

    @property
    def cycle(self) -> int:
        """Fusion cycles completed so far."""
        return self._s.cycle

    @property
    def finished(self) -> bool:
        """Whether the run has ended."""
        return self._s.finished

    @property
    def sensors(self) -> list:
        """Logical-sensor names, session order (the order rules receive their grids in)."""
        return self._s.sensors

    @property
    def fusions(self) -> list:
        """Fusion-instance names, session order."""
        return self._s.fusions

    @property
    def result(self) -> dict:
        """The run so far: ``cycles``, ``distance_cm``, ``sim_time_s``, ``wall_s``,
        ``end_reason`` (set once finished) and ``skipped_lines``."""
        return self._s.result

    def global_map(self, fusion: str):
        """The global map of fusion instance ``fusion`` (int32 evidence grid, ``[i, j]`` = X, Y).
        A read-only view into the session once it has finished; a copy before (maps grow and
        change every cycle)."""
        return self._s.global_map(fusion)

    def sensor_map(self, sensor: str):
        """The global map of logical sensor ``sensor`` (like :meth:`global_map`)."""
        return self._s.sensor_map(sensor)

    def local_map(self, sensor: str):
        """``sensor``'s local grid as the last cycle fused it (shifted to that cycle's pose,
        faults applied): a copy, on :attr:`local_geometry`."""
        return self._s.local_map(sensor)

    def probability(self, fusion: str):
        """P(occupied) of ``fusion``'s global map (float32, same shape as :meth:`global_map`),
        from its probability or log-odds layer. Raises :class:`Error` for algorithms without one."""
        return self._s.probability(fusion)

    def layers(self, fusion: str) -> list:
        """Names of the layers ``fusion`` keeps beside its decision grid."""
        return self._s.layers(fusion)

    def geometry(self, name: str) -> dict:
        """``shape``, ``cell_cm`` and ``origin_cm`` (X, Y of cell (0, 0)'s corner) of the global
        map of a fusion instance or a logical sensor."""
        return self._s.geometry(name)

    @property
    def local_geometry(self) -> dict:
        """``shape``, ``cell_cm`` and ``origin_cm`` of the local grid (in the frame that
        :attr:`local_heading` names)."""
        return self._s.local_geometry

    @property
    def local_heading(self) -> str:
        """``local_grid.heading``: ``"robot"`` (the local grid's x axis is the robot's heading)
        or ``"map"`` (it keeps the global map's axes and moves with the robot)."""
        return self._s.local_heading

    def measures(self, fusion: str) -> list:
        """``measures/<fusion>.csv`` as rows: one dict per cycle and sensor with ``cycle``,
        ``sensor``, ``TT``, ``FF``, ``TF``, ``FT``, ``UM``, ``type2``, ``weight`` and the
        algorithm's own columns (``pandas.DataFrame(rows)`` makes a table)."""
        return self._s.measures(fusion)

    def path(self) -> list:
        """The robot pose ``(x_cm, y_cm, yaw_rad)`` at every fusion cycle so far."""
        return self._s.path()

    @property
    def manifest(self) -> dict:
        """``manifest.json`` of the run so far: configuration, plugins with resolved parameters,
        counters and timings."""
        return json.loads(self._s.manifest_json())

    def write(self, out: PathLike, force: bool = False) -> str:
        """Writes the outputs ``gridfuse run`` writes (maps, pictures, measures, summary.md,
        manifest.json) into folder ``out``, swapped in whole. A non-empty folder that holds no
        GridFuse run is refused unless ``force``. Returns the folder."""
        self._s.write(os.fspath(out), force)
        return os.fspath(out)

    def __repr__(self) -> str:
        return f"<gridfuse.Session {self.name!r} cycle={self.cycle} finished={self.finished}>"


def _measure_row(row: Mapping[str, str]) -> dict:
    """A measures.csv row with typed values: names stay text, repetitions are ints, scores floats."""
    return {k: v if k in ("experiment", "algorithm") else int(v) if k == "repetition" else float(v)
            for k, v in row.items()}


def evaluate(
    design_path: PathLike,
    out: Optional[PathLike] = None,
    repetitions: Optional[int] = None,
    jobs: Optional[int] = None,
    overrides: Optional[Mapping[str, Any]] = None,
    experiments: Optional[Sequence[str]] = None,
    plugin_path: Union[None, PathLike, Iterable[PathLike]] = None,
    force: bool = False,
    progress: bool = False,
) -> dict:
    """Runs an experiment design as ``gridfuse evaluate`` does.

    ``out``: also write measures.csv, stats.json and the report there. ``repetitions`` and
    ``jobs`` (parallel sessions; results do not depend on it) default to the design's and to all
    cores; ``overrides`` apply to the base session like ``--set``; ``experiments`` selects some.

    Returns ``{"stats": <stats.json as a dict>, "measures": [rows]}``, one row per experiment,
    repetition and algorithm (``pandas.DataFrame(result["measures"])``).
    """
    stats, measures = _core.evaluate(
        os.fspath(design_path), None if out is None else os.fspath(out), repetitions or 0,
        jobs or 0, _overrides(overrides), list(experiments or []), _paths(plugin_path), force,
        progress)
    rows = [_measure_row(row) for row in csv.DictReader(io.StringIO(measures))]
    return {"stats": json.loads(stats), "measures": rows}
