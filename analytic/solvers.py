"""Solvers for the linear time-invariant phases, x' = A x + f, x(t0) = x0.

- ExactSolver / ExactSolution: x(t) from the eigendecomposition of A, exact up to
  round-off and evaluable at any t (so peaks and contact changes are found between
  samples). A configuration with a tire out of contact may have rigid vehicle modes
  (K N = 0, C N = 0: e.g. the pitch about the front axle while the rear is in the air),
  whose zero eigenvalues are defective; they are split off and solved in closed form,
  a polynomial of second degree in t, so the remaining eigenvectors stay well
  conditioned. Where they are not (cond > EIGENVECTOR_CONDITION_LIMIT), the matrix
  exponential of the augmented system [[A, f], [0, 0]] is used at each time instead.
- rk4_states / RK4Solution: the paper's fixed-step classical 4th-order Runge-Kutta (Section 3.5),
  refused where the step is unstable for the fastest eigenvalue (rk4_stability_check); its solution has
  the contract of the exact one (phases.PiecewiseSolution) on the output grid.
"""

import numpy as np
import scipy.linalg

from .outputs import AffineRows

EIGENVECTOR_CONDITION_LIMIT = 1e10


class ExactSolver:
    """The decomposition of one configuration x' = A x + f, computed once, shared by every start state.

    x = V_e c + R d: V_e the eigenvectors of the nonzero eigenvalues Lambda, R = [[N, 0], [0, N]]
    the rigid modes' displacements and velocities. c' = Lambda c + g_e; d_pos' = d_vel + g_pos,
    d_vel' = g_vel, with [g_e, g_pos, g_vel] the coordinates of f in that basis.
    """

    def __init__(self, configuration):
        a, f = configuration.state_matrix, configuration.forcing
        rigid = configuration.rigid_modes
        eigenvalues, vectors = np.linalg.eig(a)
        count = rigid.shape[1]
        if count:
            elastic = np.argsort(np.abs(eigenvalues))[2 * count:]
            eigenvalues, vectors = eigenvalues[elastic], vectors[:, elastic]
        zeros = np.zeros_like(rigid)
        self.rigid = np.block([[rigid, zeros], [zeros, rigid]])
        self.basis = np.hstack([vectors, self.rigid])
        self.configuration, self.rigid_count = configuration, count
        self.identity = AffineRows(tuple(range(len(a))), np.eye(len(a)), np.zeros(len(a)))
        self.uses_eigenvectors = bool(np.linalg.cond(self.basis) < EIGENVECTOR_CONDITION_LIMIT)
        self.eigenvalues, self.vectors = eigenvalues, vectors
        self.kept = eigenvalues.imag >= 0
        self.multiplicity = np.where(eigenvalues[self.kept].imag > 0, 2.0, 1.0)
        self._projections = {}
        if self.uses_eigenvectors:
            forcing = np.linalg.solve(self.basis, f.astype(complex))
            self.particular = -forcing[:len(eigenvalues)] / eigenvalues  # constant elastic part
            self.rigid_forcing = forcing[len(eigenvalues):].real

    def solution(self, initial_state, start_s: float = 0.0) -> "ExactSolution":
        return ExactSolution(self, np.asarray(initial_state, float), start_s)

    def projection(self, rows) -> tuple:
        """(rows V_e for Im >= 0, constant part, rigid position rows, rigid velocity rows), kept per rows object."""
        key = id(rows)
        if key not in self._projections:
            matrix = np.atleast_2d(rows.rows)
            projected = matrix @ self.vectors
            r = self.rigid_count
            constant = (projected @ self.particular).real + rows.offsets
            self._projections[key] = (rows, projected[:, self.kept], constant, matrix @ self.rigid[:, :r],
                                      matrix @ self.rigid[:, r:])
        return self._projections[key][1:]


class ExactSolution:
    """Outputs rows . x(t) + offsets of one phase from x(start_s) = x0, at any t, exact up to round-off."""

    def __init__(self, solver: ExactSolver, initial_state: np.ndarray, start_s: float):
        self.solver, self.initial_state, self.start_s = solver, initial_state, start_s
        if solver.uses_eigenvectors:
            coordinates = np.linalg.solve(solver.basis, initial_state.astype(complex))
            elastic = len(solver.eigenvalues)
            self.transient = coordinates[:elastic] - solver.particular
            self.rigid_state = coordinates[elastic:].real

    def outputs(self, rows, times_s) -> np.ndarray:
        """rows: an AffineRows (outputs.py); returns (len(rows.names), len(times_s)).

        A real A has conjugate eigenpairs with conjugate weights, so the elastic part
        Re sum_j w_j exp(lambda_j t) needs only Im(lambda_j) >= 0, the complex ones counted twice.
        """
        tau = np.atleast_1d(np.asarray(times_s, float)) - self.start_s
        s = self.solver
        if not s.uses_eigenvectors:
            return np.atleast_2d(rows.rows) @ self._states_by_expm(tau) + rows.offsets[:, None]
        projected, constant, position_rows, velocity_rows = s.projection(rows)
        weights = projected * (self.transient[s.kept] * s.multiplicity)
        values = (weights @ _exponentials(s.eigenvalues[s.kept], tau)).real + constant[:, None]
        if s.rigid_count:
            values += self._rigid_outputs(position_rows, velocity_rows, tau)
        return values

    def _rigid_outputs(self, position_rows, velocity_rows, tau):
        """Rigid modes: d_pos = d0 + (v0 + g_pos) t + g_vel t^2 / 2, d_vel = v0 + g_vel t."""
        s, r = self.solver, self.solver.rigid_count
        d0, v0 = self.rigid_state[:r], self.rigid_state[r:]
        g_pos, g_vel = s.rigid_forcing[:r], s.rigid_forcing[r:]
        constant = position_rows @ d0 + velocity_rows @ v0
        linear = position_rows @ (v0 + g_pos) + velocity_rows @ g_vel
        quadratic = position_rows @ g_vel / 2.0
        return constant[:, None] + np.outer(linear, tau) + np.outer(quadratic, tau**2)

    def state(self, time_s: float) -> np.ndarray:
        """The full state x at one time."""
        return self.outputs(self.solver.identity, [time_s])[:, 0]

    def _states_by_expm(self, tau: np.ndarray) -> np.ndarray:
        """States by the matrix exponential of [[A, f], [0, 0]] (the fallback)."""
        c = self.solver.configuration
        n = len(self.initial_state)
        augmented = np.zeros((n + 1, n + 1))
        augmented[:n, :n], augmented[:n, n] = c.state_matrix, c.forcing
        start = np.append(self.initial_state, 1.0)
        return np.column_stack([(scipy.linalg.expm(augmented * t) @ start)[:n] for t in tau])


def _exponentials(eigenvalues: np.ndarray, times_s: np.ndarray) -> np.ndarray:
    """exp(lambda_j t_k), shape (len(eigenvalues), len(times_s)).

    On a uniform grid t_k = t_0 + k dt, exp(lambda (t_0 + (b B + i) dt)) is the product
    of a block factor and an in-block factor, each an exact exp: about 2 sqrt(N)
    exponentials and N multiplications per eigenvalue instead of N exponentials,
    with no error accumulation.
    """
    count = len(times_s)
    if count < 64:
        return np.exp(np.multiply.outer(eigenvalues, times_s))
    steps = np.diff(times_s)
    if steps.max() - steps.min() > 1e-9 * abs(steps[0]):
        return np.exp(np.multiply.outer(eigenvalues, times_s))
    step = (times_s[-1] - times_s[0]) / (count - 1)
    block = int(np.ceil(np.sqrt(count)))
    blocks = -(-count // block)
    block_start = np.exp(np.multiply.outer(eigenvalues, times_s[0] + np.arange(blocks) * block * step))
    within = np.exp(np.multiply.outer(eigenvalues, np.arange(block) * step))
    grid = block_start[:, :, None] * within[:, None, :]
    return grid.reshape(len(eigenvalues), blocks * block)[:, :count]


def rk4_stability_check(state_matrix: np.ndarray, step_s: float) -> None:
    """A ValueError unless |R(lambda dt)| <= 1 for every eigenvalue, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.

    RK4's stability region reaches |omega dt| = 2.83 on the imaginary axis: a step above
    2.83 / omega_max makes the highest mode grow without bound (NaN after a few seconds).
    """
    z = np.linalg.eigvals(state_matrix) * step_s
    growth = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    worst = int(np.argmax(growth))
    if growth[worst] > 1.0 + 1e-12:
        fastest = float(np.max(np.abs(z))) / step_s
        raise ValueError(
            f"rk4_step_s = {step_s} s is unstable for this system (|R(lambda dt)| = {growth[worst]:.6g} > 1 at "
            f"|lambda| = {abs(z[worst]) / step_s:.4g} 1/s): expected rk4_step_s <= about {2.8 / fastest:.3g} s, "
            "or fewer modes, or the exact solver"
        )


class RK4Solution:
    """A run by RK4 in one contact configuration, in the contract of phases.PiecewiseSolution: the states on the
    output grid, outputs by rows at grid times, no contact changes; `samples` the outputs it was asked for. Not
    exact between samples: a peak is its largest sample (exact_between_samples False)."""

    exact_between_samples = False

    def __init__(self, in_contact, states: np.ndarray, times_s: np.ndarray, rows_for):
        self.in_contact, self.states, self.times_s = in_contact, states, np.asarray(times_s, float)
        self.changes = []
        self.samples = self.outputs(rows_for, self.times_s)

    def outputs(self, rows_for, times_s) -> np.ndarray:
        """rows_for(in_contact) -> AffineRows; the outputs at times_s, which must lie on the output grid."""
        times = np.atleast_1d(np.asarray(times_s, float))
        index = np.clip(np.searchsorted(self.times_s, times), 0, len(self.times_s) - 1)
        if not np.allclose(self.times_s[index], times, rtol=0, atol=1e-9 * max(1.0, self.times_s[-1])):
            raise ValueError("an RK4 solution has outputs on its output grid only")
        rows = rows_for(self.in_contact)
        return rows.rows @ self.states[:, index] + rows.offsets[:, None]


def rk4_states(state_matrix, initial_state, step_s: float, times_s) -> np.ndarray:
    """Classical RK4 with a fixed step: the states x' = A x at times_s (multiples of the step), (size, T)."""
    times_s = np.asarray(times_s, float)
    steps_at = np.rint(times_s / step_s).astype(int)
    if not np.allclose(steps_at * step_s, times_s, rtol=0, atol=1e-9 * max(1.0, times_s[-1])):
        raise ValueError(f"RK4 step {step_s} s does not divide the output times")
    state = np.asarray(initial_state, float).copy()
    out = np.empty((len(state), len(times_s)))
    sample, step = 0, 0
    a = state_matrix
    while sample < len(times_s):
        while sample < len(times_s) and steps_at[sample] == step:
            out[:, sample] = state
            sample += 1
        k1 = a @ state
        k2 = a @ (state + 0.5 * step_s * k1)
        k3 = a @ (state + 0.5 * step_s * k2)
        k4 = a @ (state + step_s * k3)
        state = state + step_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        step += 1
    return out
