"""The host side the 2-D and 3-D explicit solvers share: the current state of the pair, the rows the ledger
kernel recorded (read out of its ring buffer between blocks of steps), the series by channel name, and
the status check."""

from __future__ import annotations

import numpy as np

from .checks import raise_for_status

SERIES_ROWS = 64
"""Rows of the ledger's series ring buffer: the host copies it out at least every SERIES_ROWS record intervals."""


class ExplicitSolver:
    """Base of MicroSolver2D and SolidSolver3D (shoetrib.micro.solver, shoetrib.solid3d.solver).

    A subclass sets `series_names` (its ledger kernel's SERIES_NAMES) and `inverted_remedy` (what to do when
    an element inverts; `{safety}` is replaced by the time-step safety), and keeps `options`, `ledger`, the
    two `states`, `_current` (the index of the current one), `step_count`, `time` (s), `time_step` (s) and
    `_series` (the blocks of rows returned so far).
    """

    series_names: tuple[str, ...] = ()
    inverted_remedy: str = ""

    @property
    def state(self):
        """The current state (u(n), v(n-1/2))."""
        return self.states[self._current]

    def _new_rows(self, rows: int) -> np.ndarray:
        """(rows, channels) float64: the rows of the last `rows` record intervals (already counted in
        `step_count`), copied from the ring buffer after the status check."""
        interval = self.options.record_interval
        first = (self.step_count // interval - rows) % SERIES_ROWS
        self.check_status()
        buffer = self.ledger.series.numpy()
        return buffer[(first + np.arange(rows)) % SERIES_ROWS]

    def _keep_rows(self, collected: list) -> np.ndarray:
        """The rows of one `advance`, as one block kept for `series`."""
        block = np.concatenate(collected) if collected else np.zeros((0, len(self.series_names)))
        self._series.append(block)
        return block

    def series(self) -> dict[str, np.ndarray]:
        """Every row recorded so far, by channel name (units: see the ledger kernel's module)."""
        rows = np.concatenate(self._series) if self._series else np.zeros((0, len(self.series_names)))
        return {name: rows[:, i] for i, name in enumerate(self.series_names)}

    def check_status(self) -> None:
        """Raise the SimulationError for the flag the kernels raised, naming when and a remedy."""
        where = f"at t = {self.time:.4e} s (step {self.step_count}, time step {self.time_step:.3e} s)"
        raise_for_status(int(self.ledger.status.numpy()[0]), where=where, options=self.options,
                         inverted_remedy=self.inverted_remedy.format(safety=self.options.time_step_safety))
