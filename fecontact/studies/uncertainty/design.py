"""Sampling and sensitivity analysis, by SALib (Herman and Usher 2017; Iwanaga et al. 2022).

- ``sobol``: Saltelli's extension of the Sobol' sequence (scrambled, seeded), N (G + 2)
  samples for G inputs; first- and total-order indices with bootstrap confidence intervals
  (Saltelli et al. 2010). A point moved within a disc is one input (a SALib group).
- ``morris``: N trajectories of G + 1 points on 4 levels; mu*, sigma and the confidence of
  mu* (Campolongo et al. 2007).
- ``mc``: N plain Monte Carlo samples (seeded); Spearman rank correlations of each input
  with each output, and their 95 % intervals by the Fisher transform.
"""

from __future__ import annotations

import math

import numpy as np

from ...core import checks
from ...errors import InputError

METHODS = ("sobol", "morris", "mc")
DEFAULT_METHOD = "sobol"
DEFAULT_SAMPLES = 256
"""Base samples of a study (Sobol: a power of 2, N (inputs + 2) runs)."""
DEFAULT_SEED = 1
MAX_SAMPLES = 1 << 22
MAX_SEED = (1 << 32) - 1
"""Seeds are those numpy's and SALib's generators take: 0 to 2^32 - 1."""


def samples(method: str, problem: dict, n: int, seed: int) -> np.ndarray:
    """The sampled variables, one row per sample.

    Parameters
    ----------
    method : {'sobol', 'morris', 'mc'}
        Saltelli's scheme on the Sobol' sequence, Morris trajectories or plain Monte Carlo.
    problem : dict
        The SALib problem (``ranges.problem``).
    n : int
        Base samples (Sobol: a power of 2), trajectories (Morris) or samples (Monte Carlo),
        2 to ``MAX_SAMPLES``.
    seed : int
        The seed, 0 to ``MAX_SEED``.

    Returns
    -------
    numpy.ndarray, shape (rows, num_vars)
        The samples: n (G + 2) rows (Sobol), n (G + 1) (Morris) or n (Monte Carlo), for G
        inputs (groups).

    Raises
    ------
    InputError
        From ``check_design``.
    """
    n, seed = check_design(method, n, seed)
    if method == "sobol":
        from SALib.sample import sobol

        return sobol.sample(problem, n, calc_second_order=False, seed=seed)
    if method == "morris":
        from SALib.sample import morris

        return morris.sample(problem, n, num_levels=4, seed=seed)
    rng = np.random.default_rng(seed)
    return _from_unit(problem, rng.uniform(size=(n, problem["num_vars"])))


def check_design(method: str, n: int, seed: int) -> tuple[int, int]:
    """The method, the number of samples and the seed, checked before any model is built.

    Parameters
    ----------
    method : str
        Must be one of ``METHODS``.
    n : int
        The number of samples, a whole number from 2 to ``MAX_SAMPLES``; a power of 2 for
        ``'sobol'``.
    seed : int
        The seed, a whole number from 0 to ``MAX_SEED``.

    Returns
    -------
    n, seed : int
        The two as ints (``core.checks.integer``: a fractional value is refused, not cut).

    Raises
    ------
    InputError
        For a value outside these.
    """
    if method not in METHODS:
        raise InputError("method", f"{method!r} is not one of {', '.join(METHODS)}")
    n = checks.integer("samples", n, low=2, high=MAX_SAMPLES)
    seed = checks.integer("seed", seed, low=0, high=MAX_SEED)
    if method == "sobol" and n & (n - 1):
        raise InputError("samples", f"{n} is not a power of 2, which Sobol' sampling needs (e.g. 512, 1024)")
    return n, seed


def _from_unit(problem: dict, u: np.ndarray) -> np.ndarray:
    """Unit-cube samples mapped to the problem's distributions (uniform, normal)."""
    from scipy.stats import norm

    out = np.empty_like(u)
    for k, ((a, b), dist) in enumerate(zip(problem["bounds"], problem["dists"])):
        out[:, k] = a + u[:, k] * (b - a) if dist == "unif" else norm.ppf(u[:, k], loc=a, scale=b)
    return out


def block_size(method: str, problem: dict) -> int:
    """Rows that belong together in the estimator: a Saltelli block (G + 2 rows), a Morris
    trajectory (G + 1), or one Monte Carlo sample.

    Parameters
    ----------
    method : {'sobol', 'morris', 'mc'}
        The method.
    problem : dict
        The SALib problem (its ``groups`` give G).

    Returns
    -------
    int
        The rows per block.
    """
    g = len(dict.fromkeys(problem["groups"]))
    return {"sobol": g + 2, "morris": g + 1, "mc": 1}[method]


def complete_blocks(method: str, problem: dict, y: np.ndarray) -> np.ndarray:
    """The rows of the blocks in which every sample has a finite value. Dropping a whole
    block (a base sample and its cross samples, or a trajectory) keeps the estimator valid
    on the remaining base samples; it may bias it where the failures cluster.

    Parameters
    ----------
    method : {'sobol', 'morris', 'mc'}
        The method.
    problem : dict
        The SALib problem.
    y : numpy.ndarray, shape (n,)
        One output's values in sample order (NaN where missing).

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        Whether each row belongs to a complete block.
    """
    k = block_size(method, problem)
    ok = np.isfinite(y).reshape(-1, k).all(axis=1)
    return np.repeat(ok, k)


def indices(method: str, problem: dict, x: np.ndarray, y: np.ndarray, seed: int) -> dict:
    """Sensitivity of one output ``y`` (one value per sample, all finite; see
    ``complete_blocks``).

    Parameters
    ----------
    method : {'sobol', 'morris', 'mc'}
        ``'sobol'``: first- and total-order indices with bootstrap confidence (Saltelli et
        al. 2010); ``'morris'``: mu*, its confidence and sigma (Campolongo et al. 2007);
        ``'mc'``: Spearman rank correlations with 95 % Fisher intervals.
    problem : dict
        The SALib problem.
    x : numpy.ndarray, shape (n, num_vars)
        The sampled variables of the rows of ``y``.
    y : numpy.ndarray, shape (n,)
        The output's values.
    seed : int
        The seed of SALib's bootstrap.

    Returns
    -------
    dict
        Input -> {index name: value}: ``"S1"``, ``"S1_conf"``, ``"ST"``, ``"ST_conf"``;
        ``mu_star``, ``mu_star_conf``, ``sigma``; or ``spearman``, ``spearman_low``,
        ``spearman_high``. Sobol and Morris are per input (group), Monte Carlo per variable.
    """
    groups = list(dict.fromkeys(problem["groups"]))
    if method == "sobol":
        from SALib.analyze import sobol

        r = sobol.analyze(problem, y, calc_second_order=False, seed=seed)
        return {g: {"S1": float(r["S1"][k]), "S1_conf": float(r["S1_conf"][k]), "ST": float(r["ST"][k]),
                    "ST_conf": float(r["ST_conf"][k])} for k, g in enumerate(groups)}
    if method == "morris":
        from SALib.analyze import morris

        r = morris.analyze(problem, x, y, num_levels=4, seed=seed)
        return {g: {"mu_star": float(r["mu_star"][k]), "mu_star_conf": float(r["mu_star_conf"][k]),
                    "sigma": float(r["sigma"][k])} for k, g in enumerate(groups)}
    return _rank_correlations(problem, x, y)


def _rank_correlations(problem: dict, x: np.ndarray, y: np.ndarray) -> dict:
    from scipy.stats import spearmanr

    out = {}
    n = len(y)
    for k, name in enumerate(problem["names"]):
        rho = float(spearmanr(x[:, k], y).statistic) if np.ptp(y) > 0 else 0.0
        z = math.atanh(max(min(rho, 0.999999), -0.999999))        # Fisher's transform
        half = 1.96 / math.sqrt(max(n - 3, 1))
        out[name] = {"spearman": rho, "spearman_low": math.tanh(z - half), "spearman_high": math.tanh(z + half)}
    return out


def main_index(method: str) -> tuple[str, str | None]:
    """The index that ranks the inputs, and its confidence key.

    Parameters
    ----------
    method : {'sobol', 'morris', 'mc'}
        The method.

    Returns
    -------
    tuple of (str, str or None)
        ``('ST', 'ST_conf')``, ``('mu_star', 'mu_star_conf')`` or ``('spearman', None)``.
    """
    return {"sobol": ("ST", "ST_conf"), "morris": ("mu_star", "mu_star_conf"), "mc": ("spearman", None)}[method]
