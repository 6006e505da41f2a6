"""Shared fixtures: paths to the reference data, a bicycleparameters runner and a CLI runner.

Reference data live in ``tests/data/reference`` (provenance in its README.md): the
BicycleParameters measured bicycles (``bicycleparameters/*Benchmark.txt``, z down, Meijaard et
al. (2007) parameterisation), the motorcycle source sets and the MF-MC tyre coefficients. The
suite reads nothing outside the repository.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

REPO = Path(__file__).resolve().parents[1]
REFERENCE_DATA = REPO / "tests" / "data" / "reference"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The repository's copy of the reference data (``tests/data/reference``)."""
    return REFERENCE_DATA


@pytest.fixture(scope="session")
def bp_dir(shared_data: Path) -> Path:
    """The BicycleParameters measured-bicycle folder."""
    return shared_data / "bicycleparameters"


@pytest.fixture(scope="session")
def measured_files(bp_dir: Path) -> list[str]:
    """Measured bicycles: every *Benchmark.txt except the rider-only Jason* files."""
    return sorted(p.name for p in bp_dir.glob("*Benchmark.txt") if not p.name.startswith("Jason"))


def _nominal(path: Path) -> dict[str, float]:
    from bicycleparameters.io import load_parameter_text_file

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # uncertainties warns about std_dev == 0
        raw = load_parameter_text_file(str(path))
    return {k: float(getattr(v, "nominal_value", v)) for k, v in raw.items()}


@pytest.fixture(scope="session")
def bp_nominal() -> Callable[[Path], dict[str, float]]:
    """Read a BicycleParameters text file with bicycleparameters' own reader (nominal values)."""
    return _nominal


@pytest.fixture(scope="session")
def bp_model() -> Callable[[dict[str, float]], object]:
    """A bicycleparameters ``Meijaard2007Model`` for a benchmark parameter dict."""
    from bicycleparameters.models import Meijaard2007Model
    from bicycleparameters.parameter_sets import Meijaard2007ParameterSet

    def make(par: dict[str, float]) -> object:
        par = dict(par)
        par["v"] = 0.0
        return Meijaard2007Model(Meijaard2007ParameterSet(par, True))

    return make


def _match(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``b`` reordered along the last axis to match ``a`` by nearest values (row by row)."""
    a2, b2 = a.reshape(-1, a.shape[-1]), b.reshape(-1, b.shape[-1])
    out = np.empty_like(b2)
    for k, (x, y) in enumerate(zip(a2, b2, strict=True)):
        _, cols = linear_sum_assignment(np.abs(x[:, None] - y[None, :]))
        out[k] = y[cols]
    return out.reshape(b.shape)


@pytest.fixture(scope="session")
def assert_same_eigenvalues() -> Callable[..., None]:
    """Assert two (..., n) eigenvalue arrays hold the same multiset per row, to ``rtol``
    relative to max(1, |lambda|)."""

    def check(a: np.ndarray, b: np.ndarray, rtol: float, what: str = "") -> None:
        a, b = np.asarray(a, complex), np.asarray(b, complex)
        assert a.shape == b.shape, (a.shape, b.shape)
        bm = _match(a, b)
        err = np.abs(a - bm) / np.maximum(1.0, np.abs(a))
        worst = np.unravel_index(np.argmax(err), err.shape)
        assert err.max() <= rtol, f"{what}: worst relative error {err.max():.3g} at {worst}"

    return check


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]) -> Callable[[list[str]], tuple[int, str, str]]:
    """Run ``singletrack.cli.main(argv)`` in-process: (exit status, stdout, stderr)."""
    from singletrack.cli import main

    def run(argv: list[str]) -> tuple[int, str, str]:
        capsys.readouterr()  # drop anything printed before
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # typer/click exit on success and on usage errors
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        out, err = capsys.readouterr()
        return code, out, err

    return run
