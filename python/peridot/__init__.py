"""Peridot from Python: load or build a deck, run it, read its history and frames as numpy
arrays, and measure cracks and fragments as `peridot post` does.

    import peridot
    deck = peridot.Deck.load("examples/kalthoff-winkler/kalthoff-winkler-2d.yaml")
    deck["solver"]["final_time"] = 60e-6
    run = peridot.run(deck, output="out/kw", threads=2, progress=True)
    h = run.history            # {column: numpy array}
    f = run.frame(-1)          # {field: numpy array}, reference_position included
    peridot.post.cracks(run)   # the measurements of `peridot post cracks`

Bad decks raise peridot.InputError (a ValueError) with the command line's message,
FILE:LINE:COL: error: 'KEY': ...; a run that fails (diverges, cannot write) raises
peridot.RunFailure (a RuntimeError). docs/python.md has more.
"""
import copy
import json
import os
from pathlib import Path

from . import _peridot
from ._peridot import InputError, RunFailure

__all__ = ["Deck", "Run", "run", "check", "InputError", "RunFailure", "post"]


class Deck(dict):
    """A deck as nested dicts and lists, as its YAML reads. Deck.load(path) keeps the file's
    path: a deck run unchanged is run from that file (errors name its lines), and relative paths
    in it (node files) resolve against its folder. An edited or built deck is written as YAML
    next to its run's output folder (OUTPUT.yaml) and run from there."""

    def __init__(self, *args, path=None, **kwargs):
        super().__init__(*args, **kwargs)
        self.path = Path(path) if path else None
        self._loaded = copy.deepcopy(dict(self)) if path else None

    @classmethod
    def load(cls, path):
        data = _peridot.load_yaml(str(path))
        if not isinstance(data, dict):
            raise InputError(f"{path}: a deck is a YAML map of sections, got {type(data).__name__}")
        return cls(data, path=path)

    def to_yaml(self):
        return _peridot.to_yaml(dict(self))

    def save(self, path):
        Path(path).write_text(self.to_yaml())
        return Path(path)

    def edited(self):
        """True when the deck differs from the file it was loaded from (or has no file)."""
        return self._loaded is None or dict(self) != self._loaded

    def base_dir(self):
        return str(self.path.parent) if self.path else os.getcwd()

    def _text(self, output=None):
        """(text, name) to parse: the file's own text when unedited, else the YAML of the
        dicts, saved as OUTPUT.yaml when an output folder is given."""
        if not self.edited():
            return self.path.read_text(), str(self.path)
        text = self.to_yaml()
        if output is None:
            return text, f"{self.path or 'deck'} (edited in Python)"
        written = Path(str(output).rstrip("/") + ".yaml")
        written.parent.mkdir(parents=True, exist_ok=True)
        written.write_text(text)
        return text, str(written)


def _as_deck(deck):
    if isinstance(deck, Deck):
        return deck
    if isinstance(deck, (str, Path)):
        return Deck.load(deck)
    if isinstance(deck, dict):
        return Deck(copy.deepcopy(deck))
    raise TypeError(f"expected a Deck, a dict or a deck file's path, got {type(deck).__name__}")


def check(deck, model=False, threads=0):
    """Parses and checks a deck (InputError when it is bad); model=True also builds the model
    and prints its size, as `peridot check` does."""
    d = _as_deck(deck)
    text, name = d._text()
    if model:
        _peridot.check_model(text, name, d.base_dir(), threads)
    else:
        _peridot.check(text, name, d.base_dir())


class Run:
    """A run's output folder: its run.json, history and frames."""

    def __init__(self, output, status=0):
        self.output = Path(output)
        self.status = status

    @property
    def info(self):
        """run.json as a dict."""
        return json.loads((self.output / "run.json").read_text())

    @property
    def history(self):
        """history.csv: {column: numpy array}."""
        return _peridot.history(str(self.output))

    def frames(self):
        """[(time, file)] of the frames that fields.pvd lists."""
        return _peridot.frames(str(self.output))

    def frame(self, index=-1):
        """One frame's point arrays as numpy arrays ((n,) or (n, components)), with
        'reference_position' (n, 3) and 'time'."""
        frames = self.frames()
        time, file = frames[index]
        f = _peridot.frame(file)
        f["time"] = time
        return f

    def __repr__(self):
        return f"peridot.Run({str(self.output)!r})"


def run(deck, output, threads=0, progress=False):
    """Runs a deck (a Deck, a dict or a deck file's path) into the output folder and returns
    its Run. threads: OpenMP threads (0: all cores). progress: print the progress lines."""
    d = _as_deck(deck)
    text, name = d._text(output)
    status = _peridot.run(text, name, d.base_dir(), str(output), threads, progress)
    return Run(output, status)


from . import post  # noqa: E402  (post uses Run)
