"""The time-series log of a run: named float32 arrays in ``log.npz``, with their units.

Rows are appended at a fixed decimation of the control loop into preallocated arrays (grown by
doubling), so logging costs a few array copies per logged cycle. Channels that are functions of
other channels can be declared ``derived``: rows leave them out, and :meth:`RunLog.fill` writes
them once, after the loop (vectorised, off the hot path). ``save`` writes whatever was recorded
so far, so an interrupted run still leaves a readable log. Every array's unit is in the
``units`` entry of the archive (a JSON object).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


class RunLog:
    """Columns of equal length, declared once with their shapes and units.

    Args:
        channels: ``{name: (shape, unit)}``, shape of one row (``()`` for scalars).
        capacity: initial number of rows.
        derived: names of channels that rows do not give, written by :meth:`fill`.
    """

    def __init__(
        self,
        channels: dict[str, tuple[tuple[int, ...], str]],
        capacity: int = 4096,
        derived: tuple[str, ...] = (),
    ):
        unknown = set(derived) - set(channels)
        if unknown:
            raise ValueError(f"derived channels {sorted(unknown)} are not declared channels")
        self.units = {name: unit for name, (_, unit) in channels.items()}
        self._data = {name: np.zeros((capacity, *shape)) for name, (shape, _) in channels.items()}
        self._row_names = tuple(name for name in channels if name not in derived)
        self._capacity = capacity
        self.n = 0

    def append(self, **values: np.ndarray | float) -> None:
        """Append one row; every declared channel but the derived ones must be given."""
        n = self.n
        if n == self._capacity:
            for name, arr in self._data.items():
                self._data[name] = np.concatenate([arr, np.zeros_like(arr)])
            self._capacity *= 2
        data = self._data
        for name in self._row_names:
            data[name][n] = values[name]
        self.n = n + 1

    def fill(self, name: str, values: np.ndarray) -> None:
        """Write every recorded row of channel ``name`` (a derived one) at once."""
        self._data[name][: self.n] = values

    def __getitem__(self, name: str) -> np.ndarray:
        return self._data[name][: self.n]

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded rows of every channel."""
        return {name: arr[: self.n] for name, arr in self._data.items()}

    def save(self, path: Path) -> None:
        """Write ``log.npz`` (arrays plus a ``units`` JSON entry) atomically."""
        path = Path(path)
        tmp = path.with_suffix(".tmp.npz")
        # float32 halves the file (a 2.5 m walk logs ~87k rows); it resolves 0.25 um at 2.5 m.
        arrays = {k: v.astype(np.float32) for k, v in self.arrays().items()}
        np.savez_compressed(tmp, units=np.array(json.dumps(self.units)), **arrays)
        tmp.replace(path)


def load_log(path: Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Read a ``log.npz``: the arrays and their units."""
    with np.load(path) as z:
        units = json.loads(str(z["units"]))
        return {k: z[k] for k in z.files if k != "units"}, units
