"""xcheck from Python: the physics-engine cross-check of a free-floating space robot.

The same crates as the ``xcheck`` command line, called in process: the built-in paper
scenario or your own (:class:`Scenario`), one model's run as NumPy arrays (:func:`simulate`),
the exact collision audit of any trajectory held in arrays (:func:`audit`), every model
compared and judged (:func:`compare`), automatic stages planned (:func:`plan`), validation
campaigns into pandas (:func:`sweep`), the shared controller for any engine
(:class:`Controller`), the robot as MJCF and URDF (:func:`export_mjcf`, :func:`export_urdf`)
with the rigid model's dynamics to check an engine against (:mod:`xcheck.dynamics`), and
the command line itself (:func:`main`).

Conventions (docs/model.md): SI units; time ``t`` in s, shape (N,); the base pose ``base``
(N, 3) as x, y (m, the base's centre of mass) and angle phi (rad); joint angles ``q`` (N, n)
*relative* (rad; q_j is link j's angle to link j-1, the base for j = 1). Arrays are float64.

Every run releases the GIL (two threads run two simulations at once) and stops on Ctrl-C
with ``KeyboardInterrupt``, leaving no temporary file. Bad input raises ``ValueError``
(a scenario's: :class:`ScenarioError`) naming the argument or key and its value; a run that
fails at run time raises :class:`SimulationError`; a failed write :class:`OutputError`.
"""

from __future__ import annotations

import json as _json
import os as _os
import signal as _signal
import subprocess as _subprocess
import sys as _sys
import tempfile as _tempfile
from pathlib import Path as _Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as _np

from . import _native, dynamics
from ._native import (
    Controller,
    InternalError,
    OutputError,
    Scenario,
    ScenarioError,
    SimulationError,
    export_mjcf,
    export_urdf,
)

__version__: str = _native.__version__
MODELS: List[str] = list(_native.MODELS)

__all__ = [
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "OutputError",
    "InternalError",
    "Trajectory",
    "AuditReport",
    "CompareReport",
    "PlanResult",
    "Controller",
    "simulate",
    "audit",
    "compare",
    "plan",
    "sweep",
    "main",
    "write_run_csv",
    "export_mjcf",
    "export_urdf",
    "dynamics",
    "MODELS",
]

Limits = Optional[Mapping[str, int]]


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("this needs pandas: pip install pandas (or xcheck[pandas])") from e
    return pandas


def _scenario(s: Optional[Scenario], **paper: Any) -> Scenario:
    if s is None:
        return Scenario.paper(**paper)
    if isinstance(s, Scenario):
        return s
    if isinstance(s, (str, _os.PathLike)):
        return Scenario.load(_os.fspath(s))
    raise TypeError(f"scenario: expected a Scenario, a path or None, got {type(s).__name__}")


def _limits(limits: Limits) -> Optional[Dict[str, Any]]:
    # The values are checked on the native side (a ScenarioError naming the key and value).
    if limits is None:
        return None
    if not isinstance(limits, Mapping):
        raise ScenarioError(f"limits = {limits!r}: must be a dict of work budgets, e.g. {{'samples': 500000}}")
    return {str(k): v for k, v in limits.items()}


class Trajectory:
    """One model's run of one stage: every column of the trajectory CSV (docs/model.md §10).

    Arrays (float64, N samples, n joints, K obstacles), each built once on first use:
    ``t`` (N,), ``base`` (N, 3) x, y, phi, ``q`` (N, n) relative joint angles, ``tip`` and
    ``reference`` (N, 2), ``pseudo``, ``pseudo_arm``, ``clearance`` (N, K), ``active``
    (N, 2) int64 (1-based pair), ``momentum`` (N, 2) and ``angular_momentum`` (N,).
    """

    def __init__(self, native: "_native.Trajectory") -> None:
        self._native = native
        self._cache: Dict[str, Any] = {}

    def _get(self, key: str, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    model = property(lambda self: self._native.model, doc="The model's id (rigid, bondgraph, rapier).")
    stage = property(lambda self: self._native.stage, doc="The stage's name.")
    method = property(lambda self: self._native.method, doc="The method's label, e.g. 'bdf rtol=1e-8 atol=1e-10'.")
    stats = property(lambda self: self._native.stats, doc="Work counters: steps, rhs_evals, wall_time (s), ...")
    extra_columns = property(lambda self: self._native.extra_columns, doc="The model's extra CSV columns.")

    @property
    def t(self) -> _np.ndarray:
        """Time, s: shape (N,)."""
        return self._get("t", lambda: self._native.t)

    @property
    def base(self) -> _np.ndarray:
        """Base pose x (m), y (m), phi (rad): shape (N, 3)."""
        return self._get("base", lambda: self._native.base)

    @property
    def q(self) -> _np.ndarray:
        """Relative joint angles, rad: shape (N, n)."""
        return self._get("q", lambda: self._native.q)

    @property
    def tip(self) -> _np.ndarray:
        """Tip position, m: shape (N, 2)."""
        return self._get("tip", lambda: self._native.tip)

    @property
    def reference(self) -> _np.ndarray:
        """Reference tip position, m: shape (N, 2)."""
        return self._get("reference", lambda: self._native.reference)

    @property
    def active(self) -> _np.ndarray:
        """Active pair (a, b), 1-based: shape (N, 2), int64."""
        return self._get("active", lambda: self._native.active)

    def columns(self) -> Dict[str, Any]:
        """Every CSV column by name, in the CSV's order (``active`` as text 'a-b')."""
        return self._get("columns", self._native.columns)

    def _stack(self, prefix: str) -> _np.ndarray:
        cols = self.columns()
        k = 1
        out = []
        while f"{prefix}_{k}" in cols:
            out.append(cols[f"{prefix}_{k}"])
            k += 1
        return _np.stack(out, axis=1) if out else _np.zeros((len(self), 0))

    @property
    def pseudo(self) -> _np.ndarray:
        """Least pseudo-distance over the joints and the tip, m²: shape (N, K)."""
        return self._get("pseudo", lambda: self._stack("pseudo"))

    @property
    def pseudo_arm(self) -> _np.ndarray:
        """Least pseudo-distance along the arm, m²: shape (N, K)."""
        return self._get("pseudo_arm", lambda: self._stack("pseudo_arm"))

    @property
    def clearance(self) -> _np.ndarray:
        """Exact signed clearance per obstacle (least over the bodies), m: shape (N, K)."""
        return self._get("clearance", lambda: self._stack("clearance"))

    @property
    def momentum(self) -> _np.ndarray:
        """Total linear momentum, kg m/s: shape (N, 2)."""
        c = self.columns()
        return _np.stack([c["momentum_x"], c["momentum_y"]], axis=1)

    @property
    def angular_momentum(self) -> _np.ndarray:
        """Angular momentum about the system's centre of mass, kg m²/s: shape (N,)."""
        return self.columns()["angular_momentum"]

    def to_pandas(self):
        """The trajectory as a pandas DataFrame, one column per CSV column."""
        return _pandas().DataFrame(self.columns())

    def to_csv(self) -> str:
        """The CSV text, the bytes ``xcheck simulate`` writes."""
        return self._native.to_csv()

    def write_csv(self, path: Union[str, "_os.PathLike[str]"]) -> None:
        """Writes the CSV whole or not at all (the bytes of ``xcheck simulate --out``)."""
        self._native.write_csv(_os.fspath(path))

    def to_json(self) -> str:
        """The run's summary document, as ``xcheck simulate --json`` writes it."""
        return self._native.to_json()

    @property
    def summary(self) -> Dict[str, Any]:
        """:meth:`to_json` as a dict."""
        return _json.loads(self.to_json())

    def __len__(self) -> int:
        return len(self._native)

    def __repr__(self) -> str:
        return repr(self._native)


def simulate(
    scenario: Optional[Scenario] = None,
    model: str = "rigid",
    stage: Optional[str] = None,
    *,
    integrator: str = "bdf",
    dt: Optional[float] = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    substeps: int = 1,
    progress: bool = False,
    limits: Limits = None,
) -> Trajectory:
    """Runs one model on one stage (``xcheck simulate``); an automatic stage is planned first.

    ``model``: one of :data:`MODELS`; ``stage``: default the first; ``integrator`` (bdf,
    esdirk34, tsit45, rk4), ``rtol``/``atol`` of the adaptive ones, ``dt`` RK4's step or
    Rapier's, ``substeps`` Rapier's; ``progress`` draws a bar on stderr; ``limits`` raises
    work budgets as ``--limit KEY=VALUE`` does, e.g. ``{"samples": 500000}``.
    """
    return Trajectory(
        _native.simulate(
            _scenario(scenario), model, stage, integrator, dt, rtol, atol, substeps, progress, _limits(limits)
        )
    )


def _real_array(name: str, a: Any) -> _np.ndarray:
    """``a`` as float64, refusing what a conversion would lose without a word: a mask (it
    would be ignored) and an imaginary part (it would be cut off)."""
    if isinstance(a, _np.ma.MaskedArray):
        raise ValueError(f"{name}: a masked array (its mask would be ignored): pass a.filled(...) or drop the masked rows")
    try:
        raw = _np.asarray(a)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: not an array of numbers ({str(e).splitlines()[0]})") from None
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"{name}: values of dtype {raw.dtype} (expected real numbers: float or int)")
    return raw.astype(_np.float64, copy=False)


def _float_array(name: str, a: Any, ndim: int) -> _np.ndarray:
    arr = _real_array(name, a)
    if arr.ndim != ndim:
        want = "(N,)" if ndim == 1 else "(N, 3)" if name == "base" else "(N, n)"
        raise ValueError(f"{name}: shape {arr.shape}, expected {want}")
    return arr


class AuditReport:
    """The exact collision audit (``xcheck audit``): contacts, least clearances, findings
    between samples, spans it could not certify. ``to_json()`` is the ``--json`` document;
    :attr:`data` is that document as a dict."""

    def __init__(self, native: "_native.AuditReport") -> None:
        self._native = native
        self.data: Dict[str, Any] = _json.loads(native.to_json())

    exit_code = property(lambda self: self._native.exit_code, doc="0 certified clear, 1 a contact or an uncertified span.")
    certified_clear = property(lambda self: self.data["certified_clear"], doc="Nothing touches, proved between samples too.")
    any_contact = property(lambda self: self.data["any_contact"], doc="Some body touches an obstacle or another body.")
    samples = property(lambda self: self.data["samples"], doc="Number of samples audited.")

    def _pairs(self):
        for o in self.data["obstacles"]:
            for b in o["bodies"]:
                yield b
        for p in self.data["self_collision"]:
            yield p

    @property
    def contacts(self) -> List[Dict[str, Any]]:
        """Every contact interval: pair label, start and end (s)."""
        return [
            {"pair": p["label"], "start": c["start"], "end": c["end"]}
            for p in self._pairs()
            for c in p["contacts"]
        ]

    @property
    def least_clearances(self) -> Dict[str, Dict[str, float]]:
        """Per obstacle (by name), the least clearance (m) and when (s)."""
        return {o["name"]: {"clearance": o["min_clearance"], "at": o["min_at"]} for o in self.data["obstacles"]}

    @property
    def between_samples(self) -> List[Dict[str, Any]]:
        """Contacts found between two samples where both samples were clear."""
        return [dict(b, pair=p["label"]) for p in self._pairs() for b in p["between_samples"]]

    @property
    def unresolved(self) -> List[Dict[str, Any]]:
        """Spans the audit could neither prove clear nor find in contact."""
        return [{"pair": p["label"], "start": u[0], "end": u[1], "clearance": u[2]} for p in self._pairs() for u in p["unresolved"]]

    @property
    def coarse(self) -> List[Dict[str, Any]]:
        """Sample intervals too coarse to search, audited only at their samples."""
        return self.data["coarse"]

    def to_json(self) -> str:
        """The ``xcheck audit --json`` document."""
        return self._native.to_json()

    def text(self) -> str:
        """The text ``xcheck audit`` prints."""
        return self._native.text()

    def __repr__(self) -> str:
        verdict = "certified clear" if self.certified_clear else "contact" if self.any_contact else "not certified"
        return f"AuditReport({self.samples} samples: {verdict}, {len(self.contacts)} contact intervals)"


def audit(
    scenario: Optional[Scenario],
    t: Any,
    base: Any,
    q: Any,
    *,
    degrees: bool = False,
    absolute_angles: bool = False,
    limits: Limits = None,
) -> AuditReport:
    """The exact collision audit of a trajectory from arrays (``xcheck audit``, no CSV).

    ``t`` (N,) s, increasing; ``base`` (N, 3) x, y (m) and angle; ``q`` (N, n) joint angles,
    relative and in radians unless ``degrees`` (angles in degrees) or ``absolute_angles``
    (q_j the absolute link angles phi + q_1 + ... + q_j). float64 arrays are read in place.
    """
    s = _scenario(scenario)
    return AuditReport(
        _native.audit(
            s,
            _float_array("t", t, 1),
            _float_array("base", base, 2),
            _float_array("q", q, 2),
            degrees,
            absolute_angles,
            _limits(limits),
        )
    )


class CompareReport:
    """Every model on every stage, compared pair by pair and audited (``xcheck compare``).

    :attr:`agree`, :attr:`certified_clear`, :attr:`exit_code` are the verdict; :meth:`criteria`
    the per-pair criteria as a DataFrame; :meth:`run` a model's trajectory; :meth:`write` the
    folder ``xcheck compare --out`` writes; :meth:`to_json` its ``report.json``.
    """

    def __init__(self, native: "_native.CompareReport") -> None:
        self._native = native
        self.data: Dict[str, Any] = _json.loads(native.to_json())

    agree = property(lambda self: self.data["agree"], doc="Every pair within its criteria, every model conserving momentum.")
    certified_clear = property(lambda self: self.data["certified_clear"], doc="Every run certified clear by the exact audit.")
    contact = property(lambda self: self.data["contact"], doc="Some run has a contact.")
    exit_code = property(lambda self: self._native.exit_code, doc="xcheck compare's exit code.")
    stages = property(lambda self: self._native.stages, doc="The stages compared.")
    models = property(lambda self: self._native.models, doc="The models run, the reference first.")

    def verdict(self):
        """Per stage: agree, certified clear, the reference (a DataFrame)."""
        return _pandas().DataFrame(
            [
                {"stage": s["stage"], "agree": s["agree"], "certified_clear": s["certified_clear"], "reference": s["reference"]}
                for s in self.data["stages"]
            ]
        )

    def criteria(self, stage: Optional[str] = None):
        """Every pair's criteria (of ``stage``, default every stage) as a DataFrame: stage,
        model_a, model_b, criterion, value, tolerance, unit, pass, at, detail."""
        rows = []
        for s in self.data["stages"]:
            if stage is not None and s["stage"] != stage:
                continue
            for p in s["pairs"]:
                for c in p["criteria"]:
                    rows.append(
                        {
                            "stage": s["stage"],
                            "model_a": p["models"][0],
                            "model_b": p["models"][1],
                            "criterion": c["name"],
                            "value": c["value"],
                            "tolerance": c["tolerance"],
                            "unit": c["unit"],
                            "pass": c["pass"],
                            "at": c["at"],
                            "detail": c["detail"],
                        }
                    )
        if stage is not None and not rows and stage not in self.stages:
            raise ValueError(f"stage = {stage!r}: not compared; the stages are {', '.join(self.stages)}")
        return _pandas().DataFrame(rows)

    def run(self, stage: str, model: str) -> Trajectory:
        """One model's run of one stage."""
        return Trajectory(self._native.run(stage, model))

    def figure_svg(self, stage: str, name: str = "tip_path") -> str:
        """A report figure of a stage as SVG: tip_path, distances, joints or drift."""
        return self._native.figure_svg(stage, name)

    def write(self, dir: Union[str, "_os.PathLike[str]"]) -> List[str]:
        """Writes report.html, report.json, plans.json and the stage folders into ``dir``,
        replacing it as a whole (as ``xcheck compare --out DIR``); returns the paths."""
        return [str(p) for p in self._native.write(_os.fspath(dir))]

    def to_json(self) -> str:
        """``report.json``."""
        return self._native.to_json()

    def text(self) -> str:
        """The summary ``xcheck compare`` prints."""
        return self._native.text()

    def _repr_html_(self) -> str:
        import html

        head = "agree" if self.agree else "DISAGREE"
        head += ", certified clear" if self.certified_clear else ", contact" if self.contact else ", not certified"
        rows = "".join(
            f"<tr><td>{html.escape(s['stage'])}</td><td>{'yes' if s['agree'] else 'no'}</td>"
            f"<td>{'yes' if s['certified_clear'] else 'no'}</td><td>{html.escape(s['reference'])}</td></tr>"
            for s in self.data["stages"]
        )
        figures = "".join(
            f"<figure style='max-width:640px'>{self.figure_svg(s)}<figcaption>stage {html.escape(s)}: tip paths</figcaption></figure>"
            for s in self.stages
        )
        return (
            f"<div><p><b>xcheck compare</b> of {html.escape(self.data['scenario'])}: {head} (exit {self.exit_code})</p>"
            "<table><tr><th>stage</th><th>agree</th><th>certified clear</th><th>reference</th></tr>"
            f"{rows}</table>{figures}</div>"
        )

    def __repr__(self) -> str:
        return f"CompareReport(stages {', '.join(self.stages)}; models {', '.join(self.models)}; agree={self.agree}, certified_clear={self.certified_clear})"


def compare(
    scenario: Optional[Scenario] = None,
    models: Optional[Sequence[str]] = None,
    stages: Union[None, str, Sequence[str]] = None,
    *,
    reference: Optional[str] = None,
    tip_tol: Optional[float] = None,
    joint_tol: Optional[float] = None,
    interval_tol: Optional[float] = None,
    integrator: str = "bdf",
    dt: Optional[float] = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    substeps: int = 1,
    progress: bool = False,
    limits: Limits = None,
    external: Optional[Mapping[str, Any]] = None,
) -> CompareReport:
    """Every model (default all, the first the reference) on every stage (or ``stages``),
    judged pair by pair and audited, as ``xcheck compare``; tolerances as ``--tip-tol`` (m),
    ``--joint-tol`` (deg), ``--interval-tol`` (s).

    ``external`` adds outside runs, judged like models (``xcheck compare --with``): a key
    ``"NAME"`` or ``"NAME@STAGE"`` (the stage is needed when more than one is compared), a
    value that is a CSV path, a :class:`Trajectory`, or a mapping of arrays ``t`` (N,),
    ``base`` (N, 3), ``q`` (N, n) and optionally ``velocity`` (N, n + 3: the base CM's
    velocity in world axes, its rate, the joint rates) from which momentum is judged. The
    run may be sampled at any times covering the stage; it is interpolated onto the stage's."""
    if isinstance(stages, str):
        stages = [stages]
    with _tempfile.TemporaryDirectory(prefix="xcheck-external-") as folder:
        return _compare(scenario, models, stages, reference, tip_tol, joint_tol, interval_tol, integrator,
                        dt, rtol, atol, substeps, progress, limits, _external_files(external, folder))


def _external_files(external: Optional[Mapping[str, Any]], folder: str) -> List[Any]:
    """(name, CSV path, stage, label) per outside run; arrays and trajectories written into
    ``folder`` (row i of the arrays is line i + 2 of that file, as the messages say)."""
    out = []
    for key, run in (external or {}).items():
        name, _, stage = str(key).partition("@")
        if isinstance(run, (str, _os.PathLike)):
            path, label = _os.fspath(run), None
        else:
            path = _os.path.join(folder, f"{len(out)}.csv")
            if isinstance(run, Trajectory):
                run.write_csv(path)
                label = "(a Trajectory)"
            else:
                _write_arrays(run, path, name)
                label = "(arrays)"
        out.append((name, path, stage or None, label))
    return out


def _write_arrays(run: Mapping[str, Any], path: str, name: str) -> None:
    """An outside run's mapping of arrays as a CSV, its errors naming ``external[name]``."""
    try:
        t, base, q = run["t"], run["base"], run["q"]
    except (KeyError, TypeError) as e:
        raise ValueError(f"external[{name!r}]: expected a path, a Trajectory or arrays t, base, q ({e})") from None
    try:
        write_run_csv(path, t, base, q, run.get("velocity"))
    except ValueError as e:
        raise ValueError(f"external[{name!r}]: {e}") from None


def write_run_csv(path: str, t: Any, base: Any, q: Any, velocity: Any = None) -> None:
    """Another engine's run as a CSV that ``xcheck audit`` and ``xcheck compare --with``
    read (docs/model.md section 10.1): ``t`` (N,), ``base`` (N, 3), ``q`` (N, n) and, when
    given, ``velocity`` (N, n + 3) as the rate columns; every float to its last digit."""
    t, base, q = (_real_array(k, a) for k, a in (("t", t), ("base", base), ("q", q)))
    n = q.shape[1] if q.ndim == 2 else -1
    if t.ndim != 1 or base.shape != (t.shape[0], 3) or q.ndim != 2 or q.shape[0] != t.shape[0]:
        raise ValueError(f"shapes t {t.shape}, base {base.shape}, q {q.shape}; expected (N,), (N, 3), (N, n)")
    columns = [t[:, None], base, q]
    header = ["t", "base_x", "base_y", "base_angle"] + [f"q{j}" for j in range(1, n + 1)]
    if velocity is not None:
        v = _real_array("velocity", velocity)
        if v.shape != (t.shape[0], n + 3):
            raise ValueError(f"velocity shape {v.shape}, expected ({t.shape[0]}, {n + 3})")
        columns.append(v)
        header += ["base_vx", "base_vy", "base_omega"] + [f"dq{j}" for j in range(1, n + 1)]
    _np.savetxt(path, _np.hstack(columns), fmt="%.17g", delimiter=",", header=",".join(header), comments="")


def _compare(scenario, models, stages, reference, tip_tol, joint_tol, interval_tol, integrator, dt, rtol, atol,
             substeps, progress, limits, external) -> CompareReport:
    return CompareReport(
        _native.compare(
            _scenario(scenario),
            None if models is None else list(models),
            None if stages is None else list(stages),
            reference,
            tip_tol,
            joint_tol,
            interval_tol,
            integrator,
            dt,
            rtol,
            atol,
            substeps,
            progress,
            _limits(limits),
            external,
        )
    )


class PlanResult:
    """The plans of ``xcheck plan``: per automatic stage its schedule, decisions and
    candidates; :attr:`clear` is False when a stage has only a least-bad schedule."""

    def __init__(self, native: "_native.PlanResult") -> None:
        self._native = native
        self.data: Dict[str, Any] = _json.loads(native.to_json())

    clear = property(lambda self: self._native.clear, doc="Every stage has a clear, certified plan.")
    message = property(lambda self: self._native.message, doc="Why not, when not clear.")
    plans = property(lambda self: self.data["plans"], doc="Every plan: stage, schedule, decisions, found_by, contacts.")

    @property
    def schedules(self) -> Dict[str, List[Any]]:
        """Per stage, its schedule: [(time s, [a, b]), ...]."""
        return {p["stage"]: [tuple(sw) for sw in p["schedule"]] for p in self.plans}

    @property
    def decisions(self) -> Dict[str, List[Dict[str, Any]]]:
        """Per stage, every switch and why: t, reason, from, to, candidates."""
        return {p["stage"]: p["decisions"] for p in self.plans}

    def toml_lines(self) -> List[str]:
        """Each plan's schedule line to paste into the scenario."""
        return self._native.toml_lines()

    def planned_scenario(self) -> Scenario:
        """The scenario with the planned schedules in place of ``"auto"``."""
        return self._native.planned_scenario()

    def to_json(self) -> str:
        """The ``xcheck plan --json`` document."""
        return self._native.to_json()

    def __repr__(self) -> str:
        return f"PlanResult(clear={self.clear}, {self.schedules})"


def plan(
    scenario: Optional[Scenario] = None,
    stage: Optional[str] = None,
    *,
    planner_model: str = "rigid",
    progress: bool = False,
    limits: Limits = None,
) -> PlanResult:
    """Plans the automatic stages (``xcheck plan``; default scenario: ``Scenario.paper(auto=True)``)."""
    s = _scenario(scenario, auto=True)
    return PlanResult(_native.plan(s, stage, planner_model, progress, _limits(limits)))


def _cli_args(argv: Sequence[str]) -> List[str]:
    return [_sys.executable, "-m", "xcheck", *argv]


def sweep(
    file_or_dict: Union[str, "_os.PathLike[str]", Mapping[str, Any]],
    out: Union[str, "_os.PathLike[str]"],
    *,
    threads: Optional[int] = None,
    shard: Optional[str] = None,
    retry_failed: bool = False,
    progress: bool = False,
    limits: Limits = None,
):
    """Runs a validation campaign (``xcheck sweep FILE --out DIR``) and returns its summary
    as a pandas DataFrame (``summary.parquet``); ``df.attrs`` holds ``exit_code`` and ``out``.

    ``file_or_dict``: a sweep file, or its content as a dict (a relative ``base`` scenario
    path is then read from the current folder). ``shard``: ``"K/N"``. The campaign runs in a
    child process, as on a cluster: resumable (rerun into ``out`` to go on), Ctrl-C stops it
    at once (``KeyboardInterrupt``) leaving only whole files.
    """
    pd = _pandas()
    tmp = None
    if isinstance(file_or_dict, Mapping):
        text = _native.sweep_toml(_json.dumps(file_or_dict), _os.getcwd(), _limits(limits))
        fd, tmp = _tempfile.mkstemp(prefix="xcheck-sweep-", suffix=".toml", dir=_os.getcwd())
        with _os.fdopen(fd, "w") as f:
            f.write(text)
        path = tmp
    else:
        path = _os.fspath(file_or_dict)
    argv = ["sweep", path, "--out", _os.fspath(out)]
    if threads is not None:
        argv += ["--threads", str(int(threads))]
    if shard is not None:
        argv += ["--shard", str(shard)]
    if retry_failed:
        argv.append("--retry-failed")
    for k, v in (_limits(limits) or {}).items():
        argv += ["--limit", f"{k}={v}"]
    if not progress:
        argv.append("--quiet")
    try:
        proc = _subprocess.Popen(_cli_args(argv), stdout=None if progress else _subprocess.DEVNULL, stderr=_subprocess.PIPE, text=True)
        try:
            _, err = proc.communicate()
        except KeyboardInterrupt:
            proc.send_signal(_signal.SIGINT)
            proc.wait()
            raise
    finally:
        if tmp is not None:
            _os.unlink(tmp)
    code = proc.returncode
    summary = _Path(out) / "summary.parquet"
    lines = [line for line in (err or "").splitlines() if line.strip()]
    last = lines[-1].removeprefix("error: ") if lines else f"xcheck sweep exited {code}"
    if code == 2:
        raise ScenarioError(last) if "scenario" in last or "=" in last else ValueError(last)
    if code not in (0, 1) and not summary.exists():
        raise SimulationError(last)
    df = pd.read_parquet(summary)
    df.attrs["exit_code"] = code
    df.attrs["out"] = _os.fspath(out)
    return df


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs the command line (``xcheck ARGS``) in this process and returns its exit code.

    It *is* the command line: SIGINT/SIGTERM while it runs remove its temporary files and
    end the process with 130/143. For interruptible work in a session, call the functions.
    """
    args = list(_sys.argv[1:] if argv is None else argv)
    _sys.stdout.flush()
    _sys.stderr.flush()
    return _native.run_cli([str(a) for a in args])


def _console() -> None:
    """The ``xcheck`` console script."""
    if hasattr(_signal, "SIGPIPE"):
        _signal.signal(_signal.SIGPIPE, _signal.SIG_DFL)
    raise SystemExit(main())
