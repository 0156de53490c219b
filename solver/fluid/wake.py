"""The flat wake behind the trailing edge: the committed ring buffer, shedding, truncation or
lumping of the far wake, and the evaluation-time layout (midpoint lines, far-wake coarsening).

Conventions (owned by this module)
----------------------------------
* The wake is a FLAT sheet of vortex rings in the plane of the trailing edge (each spanwise
  strip j keeps the y_TE, z_TE of its trailing-edge nodes), convected with the free stream.
  Positions along it are distances travelled, D(t) = int_0^t U (trapezoidal rule over the
  steps, kept by the lattice): the line shed at time t_s lies at x = x_TE + h1/4 + D(t) - D(t_s).
  Offsets are x - (x_TE + h1/4), newest line first.
* ``shed="midpoint"`` (default): each line is moved to the midpoint of its neighbours' shed
  positions (:func:`midpoint_lines`, second order in dt; the newest ring is U dt / 2 long);
  ``"end"``: the classic lattice (first order in dt).
* Truncation (``mode``): rings whose upstream line is ``wake_length`` or more behind the
  trailing-edge line at commit leave the explicit wake. ``"truncate"`` drops them (the oldest
  kept ring's trailing segment then acts as a starting vortex at ~wake_length). ``"lumped"``
  (default) merges them into ONE far ring per strip that spans exactly the region they occupied
  (from the oldest kept line to the starting-vortex position) with the length-weighted mean
  strength, so the trailing vorticity integrated over the far wake is conserved and the steady
  far wake is represented exactly; its cost is one extra ring row.
* Coarsening (:func:`coarsen_wake`) acts at evaluation only; the committed wake is not changed.
"""

from __future__ import annotations

import math

import numpy as np

WAKE_MODES = ("lumped", "truncate")
SHED_MODES = ("midpoint", "end")


def coarsen_wake(offsets: np.ndarray, strengths: np.ndarray, ratio: float, near: float, keep_last: bool):
    """Merge wake rings behind ``near`` into blocks of length >= ratio x (distance of the block
    start from the trailing-edge line), each block one ring of the length-weighted mean
    strength. offsets (rows+1,) increasing, newest first; strengths (rows, ns). With
    ``keep_last`` the last ring (the lumped far ring) is never merged."""
    rows = strengths.shape[0]
    if ratio <= 0 or rows < 3:
        return offsets, strengths
    last = rows - 1 if keep_last else rows
    keep = [0]
    k = 0
    while k < last:
        start = offsets[k]
        if start < near:
            k += 1
        else:
            target = start + ratio * max(start, 1e-300)
            k += 1
            while k < last and offsets[k] < target:
                k += 1
        keep.append(k)
    if keep_last:
        keep.append(rows)
    keep = np.asarray(keep)
    if keep.size == rows + 1:
        return offsets, strengths
    lengths = np.diff(offsets)
    w = np.add.reduceat(lengths[:, None] * strengths, keep[:-1], axis=0)
    blk = offsets[keep[1:]] - offsets[keep[:-1]]
    return offsets[keep], w / blk[:, None]


def midpoint_lines(offsets: np.ndarray, D: float) -> np.ndarray:
    """Wake line offsets moved to the midpoints of successive shed positions.

    The line between the rings shed at t_k and t_{k+1} carries the vorticity shed during
    (t_k, t_{k+1}); placing it at the mean of the two shed positions (instead of at the older
    one) puts that vorticity at its centroid and makes the wake second order in dt."""
    lines = D - offsets  # D(t_s) of each line, newest first
    prev = np.concatenate([[D], lines[:-1]])
    return D - 0.5 * (lines + prev)


class WakeSheet:
    """The committed wake rings of one lattice: a ring buffer of strengths (rows, ns), oldest
    first from ``head``, with the D(t_s) of each ring's upstream line, plus the lumped far ring.

    ``shed`` appends the ring just shed (strength Gamma_TE) and truncates or lumps what has moved
    beyond ``wake_length``; ``offsets(D)`` gives the layout at distance D; ``get_state`` /
    ``set_state`` an exact restart.
    """

    def __init__(self, n_span: int, dt: float, wake_length: float, mode: str = "lumped"):
        if mode not in WAKE_MODES:
            raise ValueError(f"wake_mode {mode!r} is invalid: allowed {WAKE_MODES}")
        self.ns = int(n_span)
        self.dt = float(dt)
        self.wake_length = float(wake_length)
        self.mode = mode
        self.reset()

    def reset(self) -> None:
        """No wake: the starting line sits at the trailing edge."""
        ns = self.ns
        cap = int(math.ceil(self.wake_length / self.dt)) + 8
        self._wg = np.zeros((cap, ns))  # ring buffer of wake strengths
        self._wd = np.zeros(cap)  # D(t_s) of each ring's upstream line
        self.head = 0  # oldest ring
        self.count = 0
        self._d_tail = 0.0  # D of the downstream line of the oldest kept ring
        self._far_g = np.zeros(ns)
        self._far_len = 0.0

    @property
    def has_far_ring(self) -> bool:
        return self._far_len > 0

    @property
    def n_rows(self) -> int:
        """Committed wake rings per strip (the lumped far ring included)."""
        return self.count + (1 if self._far_len > 0 else 0)

    def _order(self):
        """Ring-buffer indices of the kept rings, newest first."""
        cap = self._wg.shape[0]
        return (self.head + self.count - 1 - np.arange(self.count)) % cap

    def offsets(self, D: float):
        """(x offsets of the lines behind x_TE + h1/4 at distance D, newest first, shape
        (rows+1,); strengths (rows, ns))."""
        idx = self._order()
        lines = np.concatenate([self._wd[idx], [self._d_tail]])
        strengths = self._wg[idx]
        if self._far_len > 0:
            lines = np.concatenate([lines, [self._d_tail - self._far_len]])
            strengths = np.concatenate([strengths, self._far_g[None]])
        return D - lines, strengths

    def shed(self, gamma_te: np.ndarray, D: float) -> None:
        """Append the ring between the line shed now (at D) and the previous one, strength
        gamma_te (ns,), then drop/lump the rings beyond wake_length."""
        cap = self._wg.shape[0]
        if self.count == cap:
            idx = (self.head + np.arange(self.count)) % cap
            self._wg = np.concatenate([self._wg[idx], np.zeros((cap, self.ns))])
            self._wd = np.concatenate([self._wd[idx], np.zeros(cap)])
            self.head, cap = 0, 2 * cap
        k = (self.head + self.count) % cap
        self._wg[k] = gamma_te
        self._wd[k] = D
        self.count += 1
        limit = self.wake_length * (1.0 - 1e-10)
        while self.count > 0 and D - self._wd[self.head] >= limit:
            lead = self._wd[self.head]
            length = lead - self._d_tail
            if self.mode == "lumped" and length > 0:
                total = self._far_len + length
                self._far_g = (self._far_len * self._far_g + length * self._wg[self.head]) / total
                self._far_len = total
            self._d_tail = lead
            self.head = (self.head + 1) % cap
            self.count -= 1

    def get_state(self) -> dict:
        idx = self._order()
        return {
            "wake_gamma": self._wg[idx].copy(),
            "wake_d": self._wd[idx].copy(),
            "wake_d_tail": np.array(self._d_tail),
            "far_gamma": self._far_g.copy(),
            "far_len": np.array(self._far_len),
        }

    def set_state(self, state: dict) -> None:
        wg = np.asarray(state["wake_gamma"], dtype=float).reshape(-1, self.ns)
        wd = np.asarray(state["wake_d"], dtype=float).reshape(-1)
        count = wg.shape[0]
        cap = max(self._wg.shape[0], count + 8)
        self._wg = np.zeros((cap, self.ns))
        self._wd = np.zeros(cap)
        self._wg[:count] = wg[::-1]  # stored newest first; buffer is oldest first from head 0
        self._wd[:count] = wd[::-1]
        self.head, self.count = 0, count
        self._d_tail = float(state["wake_d_tail"])
        self._far_g = np.array(state["far_gamma"], dtype=float)
        self._far_len = float(state["far_len"])
