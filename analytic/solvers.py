"""Solvers for the linear time-invariant stage III, x' = A x, x(0) = x0.

- ExactSolver / ExactSolution: x(t) = V exp(Lambda t) V^-1 x0 from the eigendecomposition of A
  (or the matrix exponential where A's eigenvectors are ill-conditioned). It can be
  evaluated at any t, so peaks are found between samples.
- rk4_outputs: the paper's fixed-step classical 4th-order Runge-Kutta (Section 3.5).
"""

import numpy as np
import scipy.linalg

EIGENVECTOR_CONDITION_LIMIT = 1e10


class ExactSolver:
    """Eigendecomposition of A, computed once and shared by every initial state."""

    def __init__(self, state_matrix: np.ndarray):
        self.state_matrix = state_matrix
        eigenvalues, eigenvectors = np.linalg.eig(state_matrix)
        self.uses_eigenvectors = np.linalg.cond(eigenvectors) < EIGENVECTOR_CONDITION_LIMIT
        self.eigenvalues = eigenvalues
        self.eigenvectors = eigenvectors
        self.kept = eigenvalues.imag >= 0
        self.multiplicity = np.where(eigenvalues[self.kept].imag > 0, 2.0, 1.0)

    def solution(self, initial_state) -> "ExactSolution":
        return ExactSolution(self, np.asarray(initial_state, float))


class ExactSolution:
    """Outputs r . x(t) of x' = A x, x(0) = x0, at any times, exact up to round-off."""

    def __init__(self, solver: ExactSolver, initial_state: np.ndarray):
        self.solver = solver
        self.initial_state = initial_state
        if solver.uses_eigenvectors:
            self.modal_state = np.linalg.solve(solver.eigenvectors, initial_state)

    def outputs(self, rows: np.ndarray, times_s) -> np.ndarray:
        """rows (k, 2n) -> outputs (k, len(times_s)).

        A real A has conjugate eigenpairs with conjugate weights, so
        r . x(t) = Re sum_j w_j exp(lambda_j t) needs only Im(lambda_j) >= 0, the
        complex ones counted twice.
        """
        rows = np.atleast_2d(rows)
        times_s = np.atleast_1d(np.asarray(times_s, float))
        if not self.solver.uses_eigenvectors:
            return rows @ self._states_by_expm(times_s)
        solver = self.solver
        weights = (rows @ solver.eigenvectors[:, solver.kept]) * (self.modal_state[solver.kept] * solver.multiplicity)
        return (weights @ _exponentials(solver.eigenvalues[solver.kept], times_s)).real

    def _states_by_expm(self, times_s: np.ndarray) -> np.ndarray:
        a = self.solver.state_matrix
        return np.column_stack([scipy.linalg.expm(a * t) @ self.initial_state for t in times_s])


def _exponentials(eigenvalues: np.ndarray, times_s: np.ndarray) -> np.ndarray:
    """exp(lambda_j t_k), shape (len(eigenvalues), len(times_s)).

    On a uniform grid t_k = t_0 + k dt, exp(lambda (t_0 + (b B + i) dt)) is the product
    of a block factor and an in-block factor, each an exact exp: about 2 sqrt(N)
    exponentials and N multiplications per eigenvalue instead of N exponentials,
    with no error accumulation.
    """
    count = len(times_s)
    steps = np.diff(times_s)
    if count < 64 or not np.allclose(steps, steps[0], rtol=1e-9, atol=0):
        return np.exp(np.multiply.outer(eigenvalues, times_s))
    step = (times_s[-1] - times_s[0]) / (count - 1)
    block = int(np.ceil(np.sqrt(count)))
    blocks = -(-count // block)
    block_start = np.exp(np.multiply.outer(eigenvalues, times_s[0] + np.arange(blocks) * block * step))
    within = np.exp(np.multiply.outer(eigenvalues, np.arange(block) * step))
    grid = block_start[:, :, None] * within[:, None, :]
    return grid.reshape(len(eigenvalues), blocks * block)[:, :count]


def rk4_outputs(state_matrix, initial_state, rows, step_s: float, times_s) -> np.ndarray:
    """Classical RK4 with a fixed step; outputs r . x at times_s (multiples of the step)."""
    rows = np.atleast_2d(rows)
    times_s = np.asarray(times_s, float)
    steps_at = np.rint(times_s / step_s).astype(int)
    if not np.allclose(steps_at * step_s, times_s, rtol=0, atol=1e-9 * max(1.0, times_s[-1])):
        raise ValueError(f"RK4 step {step_s} s does not divide the output times")
    state = np.asarray(initial_state, float).copy()
    out = np.empty((rows.shape[0], len(times_s)))
    sample, step = 0, 0
    a = state_matrix
    while sample < len(times_s):
        while sample < len(times_s) and steps_at[sample] == step:
            out[:, sample] = rows @ state
            sample += 1
        k1 = a @ state
        k2 = a @ (state + 0.5 * step_s * k1)
        k3 = a @ (state + 0.5 * step_s * k2)
        k4 = a @ (state + step_s * k3)
        state = state + step_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        step += 1
    return out
