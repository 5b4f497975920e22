"""seqsim: where a moving 3D shape resembles itself, from Python.

The same library as the ``seqsim`` command line, with numpy in and out (docs/python.md)::

    import seqsim
    V, F = seqsim.read_mesh("walk/frame_0000.obj")
    result = seqsim.run(["walk/frame_0000.obj", "walk/frame_0001.obj"], descriptors=["d2"])
    D = result.distances("d2")            # float32 N x N, shared with the result
    run = seqsim.RunDirectory("seqsim-out")  # a finished run written by the CLI or by run(output=...)

Errors are ``seqsim.Error`` subclasses: ``InputError`` (a bad file or array; ``.path``,
``.line``) and ``OptionError`` (a bad name, option or parameter) are also ``ValueError``s,
``NumericalError`` an ``ArithmeticError``, ``OutputError`` an ``OSError``.
"""

import csv
import json
import os

import numpy as np

from ._seqsim import (  # noqa: F401  (re-exported)
    Error,
    InputError,
    NumericalError,
    OptionError,
    OutputError,
    Result,
    __version__,
    descriptor_info,
    descriptor_names,
    describe,
    distance,
    evaluate,
    ground_truth,
    playlist,
    read_mesh,
    roc,
    transitions,
)
from ._seqsim import generate as _generate
from . import _seqsim

__all__ = [
    "Error", "InputError", "NumericalError", "OptionError", "OutputError", "Result", "Run", "RunDirectory",
    "__version__", "describe", "descriptor_info", "descriptor_names", "descriptors", "distance", "evaluate", "generate",
    "ground_truth", "playlist", "read_mesh", "roc", "run", "transitions",
]


def generate(motion="run-circle", frames=150, vertices=20000, body="default", seed=1, height=1.70, output=None):
    """A synthetic sequence of the procedural humanoid, as ``seqsim generate`` makes it.

    With ``output``: writes ``output/frame_0000.obj`` ... and returns their paths; without: returns
    a list of ``(V, F)`` arrays. Frames share their vertices and faces (known correspondence).
    """
    return _generate(motion, int(frames), int(vertices), body, int(seed), float(height),
                     os.fspath(output) if output is not None else "")


def descriptors():
    """Every descriptor's catalogue entry (see descriptor_info), in the order a run computes them."""
    return [descriptor_info(name) for name in descriptor_names()]


def run(frames, descriptors=None, parameters=None, metrics=None, clips=None, threads=0, seed=1, up="y",
        on_error="fail", output=None, transitions=True, progress=None, neighbors=0, neighbors_approximate=0,
        fill_holes=0, smooth=0):
    """Runs seqsim on ``frames`` and returns a :class:`Result`.

    frames: paths (str or os.PathLike) of mesh files and/or ``(V, F)`` pairs of arrays, in order.
    descriptors: names (default: every descriptor). parameters: ``{"d2.samples": 200000}`` or
    ``{"d2": {"samples": 200000}}``. metrics: ``{"d2": "chi2"}``. clips: one clip name per frame
    (default: each path's directory; "arrays" for arrays). threads: 0 = all cores; results do not
    depend on it. on_error: "fail" or "skip" for frames that cannot be read. output: a directory
    to write what the CLI writes (frames.csv, matrices, features, transitions with the default
    search, run.json). progress: a callable ``progress(described, total)``, called on this thread
    as frames are described (an exception it raises stops the run and propagates). fill_holes,
    smooth: repairs of every frame before any descriptor, as ``--fill-holes EDGES --smooth N``
    (3D video; 0 = none). The GIL is
    released while the run computes; Ctrl-C stops it cleanly (the outputs keep the finished
    frames) and raises KeyboardInterrupt.
    """
    return _seqsim._run(list(frames), clips, list(descriptors or []), dict(parameters or {}), dict(metrics or {}),
                        int(threads), int(seed), str(up), str(on_error), os.fspath(output) if output is not None else "",
                        bool(transitions), int(neighbors), int(neighbors_approximate), int(fill_holes), int(smooth),
                        progress)


class Run:
    """A run assembled frame by frame: ``add()`` frames (paths or ``(V, F)``), then ``compute()``.

    The settings are those of :func:`run`. The frames are computed together when ``compute()``
    is called (the pipeline streams them then), so the result is exactly what :func:`run` gives.
    """

    def __init__(self, **settings):
        self._settings = settings
        self._frames = []
        self._clips = []

    def add(self, frame, clip=None):
        """Appends one frame: a path or a ``(V, F)`` pair; ``clip`` names its clip."""
        self._frames.append(frame)
        self._clips.append(clip)
        return self

    def __len__(self):
        return len(self._frames)

    def compute(self):
        """Runs the pipeline on the frames added so far and returns a :class:`Result`."""
        settings = dict(self._settings)
        if any(c is not None for c in self._clips):
            settings["clips"] = list(self._clips)  # None: the frame's directory, as in run()
        return run(self._frames, **settings)


class RunDirectory:
    """A finished run directory (written by ``seqsim`` or by ``run(output=...)``), read lazily.

    ``frames``: the rows of frames.csv as dicts (numbers as int/float). ``descriptor_names``,
    ``distances(name)`` and ``features(name)``: the matrices, memory-mapped (read-only);
    ``neighbors(name)`` for a ``--neighbors K`` run.
    ``transitions``, ``eval``: transitions.json and eval.json as dicts (None when absent).
    """

    def __init__(self, directory):
        self.directory = os.fspath(directory)
        path = os.path.join(self.directory, "run.json")
        try:
            with open(path) as f:
                self.run_json = json.load(f)
        except FileNotFoundError:
            raise InputError(f"{path}: no run.json: not a finished seqsim run directory") from None
        except json.JSONDecodeError as error:
            raise InputError(f"{path}: not valid JSON ({error})") from None
        self._files = {d["name"]: d for d in self.run_json.get("descriptors", [])}

    @property
    def descriptor_names(self):
        return list(self._files)

    @property
    def frames(self):
        with open(os.path.join(self.directory, "frames.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        for row in rows:
            for key, value in row.items():
                if value is None:
                    continue
                try:
                    row[key] = int(value)
                except ValueError:
                    try:
                        row[key] = float(value)
                    except ValueError:
                        pass
        return rows

    def _npy(self, name, field):
        if name not in self._files:
            raise OptionError(f"descriptor {name} is not in the run in {self.directory}")
        file = self._files[name].get(field)
        if not file:
            raise OptionError(f"the run in {self.directory} has no {field} file for {name}")
        return np.load(os.path.join(self.directory, file), mmap_mode="r")

    def distances(self, name):
        """The N x N float32 distance matrix of descriptor ``name``, memory-mapped."""
        if self.run_json.get("neighbors"):
            raise OptionError(f"the run in {self.directory} has neighbour lists (--neighbors "
                              f"{self.run_json['neighbors']}), not dense matrices: use neighbors(name)")
        return self._npy(name, "matrix")

    def neighbors(self, name):
        """A ``--neighbors K`` run's lists of ``name``: (rows, distances), N x K int32 and float32,
        nearest first, -1 and NaN padding; memory-mapped."""
        if not self.run_json.get("neighbors"):
            raise OptionError(f"the run in {self.directory} has dense matrices, not neighbour lists: use distances(name)")
        return self._npy(name, "neighbors"), self._npy(name, "neighbor_distances")

    def features(self, name):
        """The N x D float32 descriptor vectors of ``name``, memory-mapped."""
        return self._npy(name, "features")

    def _json(self, file):
        path = os.path.join(self.directory, file)
        if not os.path.exists(path):
            return None
        with open(path) as f:
            return json.load(f)

    @property
    def transitions(self):
        return self._json("transitions.json")

    @property
    def eval(self):
        return self._json("eval.json")
