"""Test functions of the function-approximation benchmarks (thesis 6.1-6.2, LWPR's cross test).

Every function is vectorized: ``f(X)`` takes inputs of shape (N, n) and returns (N,).

- ``sine``: f1(x) = sin(4 pi sum_i x_i / n) on [-1, 1]^n, four periods along the
  diagonal (thesis eq. 6.11, Fig. 6.9 left).
- ``crossed-ridge``: f2(a, b) = max{exp(-10 a^2), exp(-50 b^2), 1.25 exp(-5 (a^2 + b^2))}
  on [-1, 1]^n (thesis eq. 6.12) with a and b the *sums* of the first and the second half
  of the inputs (the first floor(n/2) and the rest): the spec's choice (ALGORITHMS.md 4;
  the thesis' n-dimensional form is lost from the text). In 10-D, a and b spread over
  [-5, 5], so the ridges are thin oblique slabs in a function that is about 0 elsewhere.
- ``crossed-ridge-mean``: the same with a and b the *means* of the halves (a, b in
  [-1, 1] as in the two-dimensional original; kinlearn's choice until session 9): a far
  smoother function in 10-D, since a mean of five uniform inputs stays near 0.
- ``cross2d``: the same surface in two dimensions, z = max{exp(-10 x^2), exp(-50 y^2),
  1.25 exp(-5 (x^2 + y^2))} on [-1, 1]^2 (the LWPR library's cross example).
- ``linear``: f(x) = gamma * sum_i x_i on [0, 1]^n (thesis eq. 6.1, scalability).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.learning.types import FloatArray


@dataclass(frozen=True)
class TestFunction:
    """A scalar function on a box.

    Attributes:
        name: registry name.
        dims: input dimension n.
        lower: lower corner of the input box, shape (n,).
        upper: upper corner of the input box, shape (n,).
        f: vectorized function (N, n) -> (N,).
    """

    __test__ = False  # not a pytest test class

    name: str
    dims: int
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    f: Callable[[FloatArray], FloatArray]

    def __call__(self, X: FloatArray) -> FloatArray:
        """Values at the rows of X (a single point of shape (n,) gives shape (1,))."""
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        if X.shape[1] != self.dims:
            raise ValueError(f"{self.name}: inputs have {X.shape[1]} columns, expected {self.dims}")
        return self.f(X)

    def sample(self, rng: np.random.Generator, count: int) -> FloatArray:
        """``count`` inputs drawn uniformly from the box, shape (count, n)."""
        return rng.uniform(self.lower, self.upper, size=(count, self.dims))

    def grid(self, points: int) -> FloatArray:
        """A regular grid with ``points`` values per axis over the box, shape (points^n, n)."""
        axes = [np.linspace(lo, hi, points) for lo, hi in zip(self.lower, self.upper)]
        mesh = np.meshgrid(*axes, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1)


def sine(X: FloatArray) -> FloatArray:
    """f1 = sin(4 pi mean(x)): four periods on [-1, 1]^n."""
    return np.sin(4.0 * np.pi * X.mean(axis=1))


def _ridge(a: FloatArray, b: FloatArray) -> FloatArray:
    a2, b2 = a * a, b * b
    return np.maximum(np.maximum(np.exp(-10.0 * a2), np.exp(-50.0 * b2)),
                      1.25 * np.exp(-5.0 * (a2 + b2)))


def crossed_ridge(X: FloatArray) -> FloatArray:
    """f2(a, b) with a, b the sums of the two halves of the inputs (the spec's choice)."""
    h = X.shape[1] // 2
    return _ridge(X[:, :h].sum(axis=1), X[:, h:].sum(axis=1))


def crossed_ridge_mean(X: FloatArray) -> FloatArray:
    """f2(a, b) with a, b the means of the two halves of the inputs."""
    h = X.shape[1] // 2
    return _ridge(X[:, :h].mean(axis=1), X[:, h:].mean(axis=1))


def cross2d(X: FloatArray) -> FloatArray:
    """The LWPR cross: z = max{exp(-10 x^2), exp(-50 y^2), 1.25 exp(-5 (x^2 + y^2))}."""
    return _ridge(X[:, 0], X[:, 1])


def linear(X: FloatArray, gamma: float = 1.0) -> FloatArray:
    """The linear function: gamma * sum_i x_i."""
    return gamma * X.sum(axis=1)


NAMES = ("sine", "crossed-ridge", "crossed-ridge-mean", "cross2d", "linear")


def get_function(name: str, dims: int, *, gamma: float = 1.0) -> TestFunction:
    """The test function ``name`` in ``dims`` dimensions.

    Args:
        name: one of :data:`NAMES`.
        dims: input dimension (cross2d: must be 2; the crossed ridges: at least 2).
        gamma: gradient of ``linear``.

    Raises:
        UnknownNameError: unknown name.
        ConfigError: a dimension the function does not support.
    """
    if dims < 1:
        raise ConfigError(f"dims = {dims}: expected >= 1", field="dims", value=dims,
                          expected=">= 1")
    sym = ((-1.0,) * dims, (1.0,) * dims)
    if name == "sine":
        return TestFunction("sine", dims, *sym, sine)
    if name in ("crossed-ridge", "crossed-ridge-mean"):
        if dims < 2:
            raise ConfigError(f"{name} needs dims >= 2", field="dims", value=dims,
                              expected=">= 2")
        f = crossed_ridge if name == "crossed-ridge" else crossed_ridge_mean
        return TestFunction(name, dims, *sym, f)
    if name == "cross2d":
        if dims != 2:
            raise ConfigError(f"cross2d is two-dimensional, got dims = {dims}", field="dims",
                              value=dims, expected="2")
        return TestFunction("cross2d", 2, *sym, cross2d)
    if name == "linear":
        return TestFunction("linear", dims, (0.0,) * dims, (1.0,) * dims,
                            lambda X: linear(X, gamma))
    import difflib

    close = difflib.get_close_matches(name, NAMES, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise UnknownNameError(f"unknown test function {name!r}{hint} (known: {', '.join(NAMES)})")


def constant_error_factor(n: int, *, samples: int = 1_000_000, seed: int = 0) -> float:
    """c_n = E|sum_i (u_i - 1/2)| for u_i ~ U[0, 1] (thesis 6.1; Monte Carlo for n >= 3).

    A hypercube RF of side w with a constant prediction on f = gamma sum x has the mean
    absolute error gamma * w * c_n.
    """
    if n == 1:
        return 0.25
    if n == 2:
        return 1.0 / 3.0
    rng = np.random.default_rng(seed)
    total, done = 0.0, 0
    while done < samples:
        m = min(200_000, samples - done)
        total += float(np.abs(rng.random((m, n)).sum(axis=1) - 0.5 * n).sum())
        done += m
    return total / samples


def optimal_population(gamma: float, eps0: float, n: int) -> tuple[float, float]:
    """Thesis eqs. 6.4-6.5: the optimal hypercube side w* and population N_opt on [0, 1]^n.

    Returns:
        (w*, N_opt) with w* = eps0 / (gamma c_n) and N_opt = (gamma c_n / eps0)^n.
    """
    c = constant_error_factor(n)
    w = eps0 / (gamma * c)
    return w, math.pow(1.0 / w, n)
