"""The coupled system as a piecewise-linear one: exact phases between tire contact changes.

In each contact configuration the system is linear time-invariant (system.py) and is
propagated exactly (solvers.AffineSolver). A tire is in contact while its compression
and its linear force W + k b.u + c b.u' are both positive, the compression-only law of
the engines. Each change of contact is located on the output grid, then refined by
REFINE_ROUNDS rounds of vectorised sub-sampling (REFINE_POINTS points each: 1.2e-7 s at a
0.5 ms output step), then interpolated linearly; the next phase starts there from the state at that instant
(displacements and velocities continuous: a spring passes no impulse).
"""

from dataclasses import dataclass

import numpy as np


TIRES = ("front", "rear")
REFINE_POINTS = 65
REFINE_ROUNDS = 2            # 0.5 ms / 64^2 = 1.2e-7 s, then linear interpolation of the crossing
WINDOW_SAMPLES = (256, 1024)   # grid samples per monitoring call: doubling from the first to the second
START_GUARD_S = 1e-12        # a new phase is monitored strictly after its start
MAX_CHANGES = 500            # more contact changes than this in one run: chattering, refused


@dataclass(frozen=True)
class ContactChange:
    time_s: float
    tire: str       # "front" | "rear" (the deck's wheels: analytic/deck.py)
    kind: str       # "landing" | "lift-off"


@dataclass(frozen=True)
class Phase:
    start_s: float
    end_s: float
    in_contact: tuple[bool, ...]
    solution: object  # solvers.AffineSolution


class PiecewiseSolution:
    """The phases of one run; outputs at any times, each from the phase that holds it.

    samples: the outputs recorded on the grid while integrating (rows after the monitors); exact between the
    samples too (a peak may be refined there).
    """

    exact_between_samples = True

    def __init__(self, phases: list[Phase], changes: list[ContactChange], samples: np.ndarray):
        self.phases, self.changes, self.samples = phases, changes, samples
        self.starts = np.array([phase.start_s for phase in phases])

    def outputs(self, rows_for, times_s) -> np.ndarray:
        """rows_for(in_contact) -> AffineRows; returns (outputs, len(times_s))."""
        times = np.atleast_1d(np.asarray(times_s, float))
        owner = np.clip(np.searchsorted(self.starts, times, side="right") - 1, 0, len(self.phases) - 1)
        result = None
        for index in np.unique(owner):
            phase = self.phases[index]
            chosen = owner == index
            values = phase.solution.outputs(rows_for(phase.in_contact), times[chosen])
            if result is None:
                result = np.empty((values.shape[0], len(times)))
            result[:, chosen] = values
        return result


def integrate(solver_for, rows_for, state, in_contact, times_s, switching=TIRES, max_changes=MAX_CHANGES,
              tires=TIRES):
    """The piecewise solution from state at times_s[0], with its outputs sampled on the grid times_s.

    solver_for(in_contact) -> ExactSolver; rows_for(in_contact) -> AffineRows whose first
    2 x len(tires) rows are the monitors (outputs.monitor_rows: the tires' compressions, then their linear
    forces) and the rest the outputs to sample; switching: the tires whose contact may
    change; max_changes: how many changes to follow (then no more switching); tires: their names.
    """
    monitors = 2 * len(tires)
    start = float(times_s[0])
    phases, changes, blocks, done = [], [], [], 0
    while True:
        solution = solver_for(in_contact).solution(state, start)
        rows = rows_for(in_contact)
        remaining = times_s[done:]
        if not switching or len(changes) >= max_changes:
            blocks.append(solution.outputs(rows, remaining)[monitors:])
            phases.append(Phase(start, np.inf, in_contact, solution))
            return PiecewiseSolution(phases, changes, np.concatenate(blocks, axis=1))
        change, sampled = _next_change(solution, rows, in_contact, start, remaining, switching, tires)
        blocks.append(sampled)
        done += sampled.shape[1]
        if change is None:
            phases.append(Phase(start, np.inf, in_contact, solution))
            return PiecewiseSolution(phases, changes, np.concatenate(blocks, axis=1))
        if len(changes) >= MAX_CHANGES:
            raise ValueError(f"more than {MAX_CHANGES} tire contact changes before t = {change.time_s:.6g} s "
                             "(chattering contact): the piecewise-linear model cannot follow it")
        phases.append(Phase(start, change.time_s, in_contact, solution))
        changes.append(change)
        state = solution.state(change.time_s)
        tire = tires.index(change.tire)
        in_contact = tuple(not c if i == tire else c for i, c in enumerate(in_contact))
        start = change.time_s


def contact_status(values: np.ndarray, count: int = len(TIRES)) -> np.ndarray:
    """(count, T) in-contact flags from the monitor values (2 count, T): compression > 0 and linear force > 0."""
    return (values[:count] > 0.0) & (values[count:2 * count] > 0.0)


def _next_change(solution, rows, in_contact, start, times_s, switching, tires):
    """(the earliest ContactChange after start or None, the outputs sampled on times_s before it)."""
    count = len(tires)
    expected = np.array(in_contact)[:, None]
    watched = np.array([tire in switching for tire in tires])[:, None]
    first, size, left, sampled = 0, WINDOW_SAMPLES[0], start, []
    while first < len(times_s):
        window = times_s[first:first + size]
        values = solution.outputs(rows, window)
        flipped = (contact_status(values, count) != expected) & watched & (window > start + START_GUARD_S)
        columns = np.flatnonzero(flipped.any(axis=0))
        if len(columns):
            k = columns[0]
            sampled.append(values[2 * count:, :k])
            bracket = (window[k - 1] if k else left, window[k])
            found = [_refine(solution, rows, i, in_contact[i], count, *bracket) for i in np.flatnonzero(flipped[:, k])]
            time, tire = min(found)
            kind = "lift-off" if in_contact[tire] else "landing"
            return ContactChange(time, tires[tire], kind), np.concatenate(sampled, axis=1)
        sampled.append(values[2 * count:])
        left = window[-1]
        first, size = first + size, min(2 * size, WINDOW_SAMPLES[1])
    return None, np.concatenate(sampled, axis=1) if sampled else np.empty((rows.rows.shape[0] - 2 * count, 0))


def _refine(solution, rows, tire: int, touching: bool, count: int, left: float, right: float) -> tuple[float, int]:
    """(time at which the tire's contact status changes from `touching`, tire) within [left, right].

    Sub-sampling narrows the bracket to REFINE_POINTS^-REFINE_ROUNDS of an output step; the
    crossing is then the zero of the governing monitor (the compression or the linear force,
    whichever changes sign) interpolated linearly across the last bracket.
    """
    for _ in range(REFINE_ROUNDS):
        points = np.linspace(left, right, REFINE_POINTS)
        values = solution.outputs(rows, points)
        status = contact_status(values, count)[tire]
        changed = np.flatnonzero(status != touching)
        j = changed[0] if len(changed) else len(points) - 1
        if j == 0:
            return float(points[0]), tire
        left, right = points[j - 1], points[j]
        before, after = values[[tire, count + tire], j - 1], values[[tire, count + tire], j]
    crossing = (before > 0) != (after > 0)
    fractions = [b / (b - a) for b, a, c in zip(before, after, crossing) if c]
    return float(left + (min(fractions) if fractions else 1.0) * (right - left)), tire
