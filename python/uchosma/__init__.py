"""uchosma: tuning and verifying uniform continuous higher-order sliding-mode controllers.

The Python face of the C++ library (README.md "Library", docs/python.md)::

    import uchosma
    problem = uchosma.load_problem("problems/robot_arm.toml")
    tuned = uchosma.tune(problem, budget=100)
    report = uchosma.verify(problem, gains=tuned)

Results are plain dicts with the fields of the programs' JSON files: ``check_conditions`` those
of ``uchosma-verify --conditions-only --json``, ``verify`` those of report.json, ``tune`` those
of summary.json (plus ``gains``, gains.json, and ``report``). ``simulate`` returns numpy arrays.
Long calls release the GIL; a callback sees their progress, and Ctrl-C (KeyboardInterrupt) stops
them cleanly: a stopped tune returns its best gains so far with ``termination == "interrupted"``.
Bad input raises ``ProblemError`` (a ValueError) with the library's message,
``FILE:LINE:COLUMN: KEY: REASON``.
"""

import json as _json
import os as _os

import numpy as _np  # noqa: F401  (simulate's arrays; imported so that a missing numpy says so here)

from . import _uchosma
from ._uchosma import InfeasibleError, Problem, ProblemError

__all__ = [
    "Problem",
    "ProblemError",
    "InfeasibleError",
    "load_problem",
    "problem_from_dict",
    "with_gains",
    "gains",
    "simulate",
    "check_conditions",
    "verify",
    "tune",
]


def load_problem(path):
    """Reads a problem file (TOML, problems/README.md) and returns a ``Problem``.

    Raises ``ProblemError`` naming the file, line, column, key and reason of what is wrong.
    """
    return _uchosma.load_problem(_os.fspath(path))


def problem_from_dict(problem):
    """A ``Problem`` from plain values: a dict with the keys and tables of a problem file
    (problems/README.md), e.g. ``{"name": ..., "plant": {"kind": "chain", "n": 2}, ...}``.

    Values are numbers, strings, booleans, lists and dicts (numpy arrays are taken as lists);
    nothing is evaluated: the dict is read by the problem-file reader, with the same checks.
    Raises ``ProblemError`` whose message is ``<dict>: KEY: REASON``.
    """
    if not isinstance(problem, dict):
        raise TypeError("problem_from_dict: expected a dict, got " + type(problem).__name__)
    return _uchosma.problem_from_dict(problem)


def _as_problem(problem):
    if isinstance(problem, Problem):
        return problem
    if isinstance(problem, dict):
        return problem_from_dict(problem)
    if isinstance(problem, (str, _os.PathLike)):
        return load_problem(problem)
    raise TypeError("expected a uchosma.Problem, a dict or a problem file, got " + type(problem).__name__)


def with_gains(problem, gains):
    """``problem`` with its controllers replaced by ``gains`` (a new Problem; None: unchanged).

    ``gains`` is a gains file's path, a gains object (the ``controller`` object of
    check_conditions, ``{"controller": ...}``, ``{"controllers": [...]}``; problems/README.md
    "Gains files") or the result of ``tune`` (its ``gains``).
    """
    problem = _as_problem(problem)
    if gains is None:
        return problem
    if isinstance(gains, (str, _os.PathLike)):
        return _uchosma.with_gains_file(problem, _os.fspath(gains))
    if isinstance(gains, dict):
        if "termination" in gains and "gains" in gains:  # a tune result
            if gains["gains"] is None:
                raise ValueError("with_gains: the tune evaluated no gains")
            gains = gains["gains"]
        return _uchosma.with_gains(problem, _json.dumps(gains), "<gains>")
    raise TypeError("gains: expected a path or a dict, got " + type(gains).__name__)


def gains(problem):
    """The problem's controllers as a gains object (the shape of gains.json)."""
    return _json.loads(_uchosma.gains_json(_as_problem(problem)))


def simulate(problem, ic, gains=None, horizon=None, output_rate=0.0, vector_lanes=True):
    """Simulates one initial condition ``ic`` (chain coordinates, plus the law's own states where
    it has any) with the problem's engine, step and scenario settings.

    ``horizon`` replaces the scenario's; ``output_rate`` is samples per second of the returned
    trajectory (0: every step); ``vector_lanes=False`` forces the scalar engine.

    Returns a dict: ``status``, ``engine``, ``settling_time`` (None unless settled),
    ``entered_at``, ``t_end``, ``steps``, ``peak_u``, ``total_variation``, ``integral_u2``,
    ``itae``, ``sup_sigma_after_settling``, ``disturbance_error_after_settling``, ``message``, and
    float64 arrays ``t`` (N,), ``e`` (N, chain coordinates), ``x`` (N, physical state),
    ``u`` (N, inputs), ``sigma``, ``disturbance`` and ``disturbance_estimate`` (N, loops; NaN where
    a law has no σ or estimate).
    """
    problem = with_gains(problem, gains)
    ic = [float(v) for v in _np.asarray(ic, dtype=float).ravel()]
    return _uchosma.simulate(problem, ic, None if horizon is None else float(horizon), float(output_rate),
                             bool(vector_lanes))


def check_conditions(problem, gains=None):
    """Theorem 1 / Lemma 1 conditions of the problem's gains (or of ``gains``): the object of
    ``uchosma-verify --conditions-only --json`` (README.md "Checking a controller's gains")."""
    return _json.loads(_uchosma.check_conditions(with_gains(problem, gains)))


def verify(problem, gains=None, out_dir=None, callback=None, **options):
    """Verifies the problem's gains (or ``gains``) as ``uchosma-verify`` does and returns
    report.json's object (README.md "Reports"); with ``conditions_only=True`` the conditions'
    object, as ``check_conditions``.

    Options (the program's defaults): ``conditions_only`` (False), ``threads`` (0: all cores),
    ``seed`` (1), ``lemma1`` (True), ``adversarial`` (True), ``adversarial_starts`` (3),
    ``adversarial_evaluations`` (60), ``uniformity`` (True), ``uniformity_max_exponent`` (6),
    ``compare`` (list of labels or kinds; default the problem's [compare] section).

    ``out_dir``: write the report folder there (report.json, report.md, report.html, plots), as
    ``uchosma-verify --out``; with conditions_only, ``conditions.json``.
    ``callback(progress)``: called with ``{"stage", "fraction", "elapsed_seconds"}``; returning
    True stops the run (the verdict is then at best inconclusive and ``interrupted`` is true), as
    does KeyboardInterrupt; any other exception it raises stops the run and is raised again.
    """
    problem = with_gains(problem, gains)
    text = _uchosma.verify(problem, options, callback, "" if out_dir is None else _os.fspath(out_dir))
    return _json.loads(text)


def tune(problem, out_dir=None, verify=None, callback=None, resume=None, **options):
    """Tunes the problem's free parameters ([tuning], problems/README.md) as ``uchosma-tune``
    does and returns summary.json's object plus ``gains`` (gains.json's object, None when no
    gains were evaluated) and ``report`` (the verification's object, or None).

    Options (the program's defaults): ``optimizer`` ("default"), ``budget`` (1000), ``seed``
    (1), ``threads`` (0), ``loops`` (every uchosma loop), ``tune_step`` (0: automatic),
    ``max_rounds`` (4), ``exchange_tolerance`` (0.02), ``add_per_round`` (3),
    ``global_stages`` (1), ``local_starts`` ("best"), ``checkpoint_every`` (10),
    ``checkpoint_seconds`` (1.0). ``resume``: a checkpoint (dict, or the path of checkpoint.json)
    of an earlier run of the same set-up.

    ``verify``: None (no verification), "conditions" or "full": the verification that ends
    ``uchosma-tune --verify`` (then summary.json's ``verification`` and ``verified``).
    ``out_dir``: write the program's folder there (gains.json, history.csv, checkpoint.json,
    summary.json and, with ``verify``, report/).
    ``callback(progress)``: called after every evaluation with ``{"evaluations", "budget",
    "round", "best", "best_feasible", "elapsed_seconds", "stage"}`` (and during the verification
    with verify's progress); returning True or raising KeyboardInterrupt (Ctrl-C) stops the tune:
    the result is then ``termination == "interrupted"`` with the best gains so far.
    """
    problem = _as_problem(problem)
    if resume is not None:
        if isinstance(resume, (str, _os.PathLike)):
            with open(resume, encoding="utf-8") as f:
                resume = _json.load(f)
        options["resume"] = _json.dumps(resume)
    text = _uchosma.tune(problem, options, callback, "" if out_dir is None else _os.fspath(out_dir),
                         "" if verify is None else str(verify))
    return _json.loads(text)
