"""Parameter types and the rules they obey, written once.

The LeafSystems validate their parameters with these checks at construction, and the
scenario layer (``ffsm.diagrams.scenario``) reuses the same dataclasses and checks, so a
rule and its message exist in one place. Every failure is a :class:`ParameterError`
(a ``ValueError``) whose one-line message names the field and what is allowed.
"""

import dataclasses as dc
import functools
import math
import types
import typing
from collections.abc import Sequence
from typing import Any

import numpy as np

from ffsm.models.errors import ParameterError  # noqa: F401 (re-exported: the scenario layer's name)


def finite(name: str, value) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, "must be a number", value) from None
    if isinstance(value, bool) or not math.isfinite(x):
        raise ParameterError(name, "must be a finite number", value)
    return x


def positive(name: str, value) -> float:
    x = finite(name, value)
    if x <= 0:
        raise ParameterError(name, "must be > 0", value)
    return x


def nonnegative(name: str, value) -> float:
    x = finite(name, value)
    if x < 0:
        raise ParameterError(name, "must be >= 0", value)
    return x


def in_open_interval(name: str, value, lo: float, hi: float) -> float:
    x = finite(name, value)
    if not lo < x < hi:
        raise ParameterError(name, f"must lie in ({lo:g}, {hi:g})", value)
    return x


def positive_int(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value <= 0:
        raise ParameterError(name, "must be a positive integer", value)
    return int(value)


def positive_odd_int(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value <= 0 or value % 2 == 0:
        raise ParameterError(name, "must be a positive odd integer", value)
    return int(value)


def vector(name: str, value, n: int, *, rule: str = "finite") -> np.ndarray:
    """A length-``n`` float vector; ``rule`` is ``finite``, ``positive`` or ``nonnegative``."""
    try:
        arr = np.array(value, dtype=float).reshape(-1)
        ok_shape = np.ndim(value) == 1 and arr.size == n
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a list of {n} numbers", value) from None
    if not ok_shape:
        raise ParameterError(name, f"must be a list of {n} numbers", value)
    if any(isinstance(v, bool) for v in np.asarray(value, dtype=object).reshape(-1)):
        raise ParameterError(name, f"must be a list of {n} numbers", value)
    if not np.all(np.isfinite(arr)):
        raise ParameterError(name, f"must be {n} finite numbers", value)
    if rule == "positive" and np.any(arr <= 0):
        raise ParameterError(name, f"must be {n} numbers > 0", value)
    if rule == "nonnegative" and np.any(arr < 0):
        raise ParameterError(name, f"must be {n} numbers >= 0", value)
    return arr


def matrix(name: str, value, rows: int, cols: int, *, rule: str = "finite") -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a {rows}x{cols} list of lists of numbers", value) from None
    if arr.shape != (rows, cols):
        raise ParameterError(name, f"must be a {rows}x{cols} list of lists of numbers", value)
    if not np.all(np.isfinite(arr)):
        raise ParameterError(name, "must hold finite numbers only", value)
    if rule == "nonnegative" and np.any(arr < 0):
        raise ParameterError(name, "must hold numbers >= 0 only", value)
    return arr


#: metadata of a dataclass field with one entry per joint: a list of n numbers, or of n rows
#: (``"rows"``), where one number (one row) stands for every joint. The scenario expands the
#: one-number form to n entries and refuses the paper's defaults for a robot other than the paper's arm.
PER_JOINT = {"per_joint": "vector"}
PER_JOINT_ROWS = {"per_joint": "rows"}


def per_joint_fields(t) -> dict[str, str]:
    """Field name -> "vector" or "rows" for the per-joint fields of dataclass ``t``."""
    return (
        {f.name: f.metadata["per_joint"] for f in dc.fields(t) if "per_joint" in f.metadata}
        if dc.is_dataclass(t)
        else {}
    )


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def joint_vector(name: str, value, n: int, *, rule: str = "finite") -> np.ndarray:
    """n numbers, one per joint; one number (or a list of one) stands for every joint."""
    if _is_number(value):
        value = [value] * n
    elif isinstance(value, (list, tuple, np.ndarray)) and len(value) == 1 and n != 1 and np.ndim(value) == 1:
        value = list(value) * n
    return vector(name, value, n, rule=rule)


def joint_rows(name: str, value, n: int, *, rule: str = "finite") -> np.ndarray:
    """An n×K matrix, one row per joint; one row (a list of K numbers, or a list of one row)
    stands for every joint."""
    if isinstance(value, (list, tuple)) and value and all(_is_number(v) for v in value):
        value = [list(value)] * n
    elif isinstance(value, (list, tuple)) and len(value) == 1 and n != 1:
        value = list(value) * n
    try:
        cols = len(value[0])
    except (TypeError, IndexError, KeyError):
        raise ParameterError(
            name, f"must be a {n}xK list of lists of numbers (one row per joint, or one row for all)", value
        ) from None
    return matrix(name, value, n, cols, rule=rule)


def odd_ratio(prefix: str, num_name: str, num, den_name: str, den, *, relation: str) -> float:
    """Two positive odd integers with ``relation`` ``"<"`` (p < q) or ``">"`` (m1 > n1)."""
    a = positive_odd_int(f"{prefix}{num_name}", num)
    b = positive_odd_int(f"{prefix}{den_name}", den)
    if relation == "<" and not a < b:
        raise ParameterError(f"{prefix}{num_name}", f"must be < {den_name} = {b}", a)
    if relation == ">" and not a > b:
        raise ParameterError(f"{prefix}{num_name}", f"must be > {den_name} = {b}", a)
    return a / b


# --------------------------------------------------------------------------------------
# Raw YAML against a dataclass schema (the scenario's loader and controllers' Params).


def is_dataclass_type(t) -> bool:
    return isinstance(t, type) and (dc.is_dataclass(t) or hasattr(t, "__fields__"))


def dataclass_fields(t) -> dict[str, Any]:
    if dc.is_dataclass(t):
        return dict(_type_hints(t))
    return {f.name: f.type for f in t.__fields__}


@functools.lru_cache(maxsize=256)
def _type_hints(t) -> dict[str, Any]:
    return typing.get_type_hints(t)


def is_optional(t) -> bool:
    """Whether type ``t`` is ``X | None`` (or ``Optional[X]``, or another union)."""
    return typing.get_origin(t) in (typing.Union, types.UnionType)


def check_raw(path: str, value, t) -> None:
    """Walks raw YAML ``value`` against type ``t``; raises ParameterError naming ``path``."""
    origin = typing.get_origin(t)
    if is_optional(t):  # X | None
        if value is None:
            return
        (t,) = [a for a in typing.get_args(t) if a is not type(None)]
        origin = typing.get_origin(t)
    if is_dataclass_type(t):
        if not isinstance(value, dict):
            raise ParameterError(path, "must be a mapping of fields", value)
        fields = dataclass_fields(t)
        for key, sub in value.items():
            if key not in fields:
                raise ParameterError(f"{path}.{key}".lstrip("."), "unknown key; allowed: " + ", ".join(fields))
            check_raw(f"{path}.{key}".lstrip("."), sub, fields[key])
        return
    if origin is dict:
        value_type = typing.get_args(t)[1]
        if not isinstance(value, dict):
            raise ParameterError(path, "must be a mapping (name: value)", value)
        for key, sub in value.items():
            check_raw(f"{path}.{key}", sub, value_type)
        return
    if origin is list:
        (item,) = typing.get_args(t)
        if not isinstance(value, list):
            raise ParameterError(path, "must be a list", value)
        for i, sub in enumerate(value):
            check_raw(f"{path}[{i}]", sub, item)
        return
    if t is bool:
        if not isinstance(value, bool):
            raise ParameterError(path, "must be true or false", value)
    elif t is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(path, "must be an integer", value)
    elif t is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(path, "must be a number", value)
        if not math.isfinite(value):
            raise ParameterError(path, "must be a finite number (no NaN or inf; no limit is `null`)", value)
    elif t is str:
        if not isinstance(value, str):
            raise ParameterError(path, "must be a string", value)


# --------------------------------------------------------------------------------------
# Parameter dataclasses: the scenario YAML loads straight into these (yaml_load_typed).


@dc.dataclass
class BoundParams:
    """Prescribed performance function ρ_i(t) = (ρ0_i − ρ∞_i) e^(−l0_i t) + ρ∞_i (eq. 22). Each
    is one number for every joint (a list of one) or one per joint; rad for a revolute joint,
    m for a prismatic one (l0 in 1/s)."""

    rho0: list[float] = dc.field(default_factory=lambda: [0.15], metadata=PER_JOINT)  # initial half-width
    rho_inf: list[float] = dc.field(default_factory=lambda: [5e-6], metadata=PER_JOINT)  # final half-width
    l0: list[float] = dc.field(default_factory=lambda: [2.5], metadata=PER_JOINT)  # decay rate

    def arrays(self, n: int, prefix: str = "bound.") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ρ0, ρ∞, l0), n entries each, checked: ρ0 > ρ∞ > 0 and l0 > 0 for every joint."""
        r0 = joint_vector(prefix + "rho0", self.rho0, n, rule="positive")
        ri = joint_vector(prefix + "rho_inf", self.rho_inf, n, rule="positive")
        bad = np.flatnonzero(~(r0 > ri))
        if bad.size:
            raise ParameterError(
                prefix + "rho0", f"must be > rho_inf = {ri[bad[0]]:g} (joint {bad[0] + 1})", float(r0[bad[0]])
            )
        return r0, ri, joint_vector(prefix + "l0", self.l0, n, rule="positive")

    def validate(self, prefix: str = "bound.", n: int | None = None) -> "BoundParams":
        self.arrays(n_joints(n, self.rho0, self.rho_inf, self.l0), prefix)
        return self


def n_joints(n, *values) -> int:
    """The number of joints to validate per-joint ``values`` for: ``n`` when given, else the
    longest of them (one number counts 1)."""
    return n if n is not None else max((len(v) if isinstance(v, (list, tuple, np.ndarray)) else 1) for v in values)


@dc.dataclass
class SurfaceParams:
    """The NFTSS of eqs. (13)-(15), Table 2."""

    m1: int = 9  # σ1 = (m1/n1)/2 · (1 + sgn(‖e1‖ − 1)) of eq. (13); odd, m1 > n1
    n1: int = 7  # see m1; odd
    p: int = 11  # the exponent p/q of sig^(p/q)(e1) in eqs. (13)-(14); odd, p < q
    q: int = 13  # see p; odd
    eps0: float = 0.001  # ε0 of eq. (14): s_ρ's linear branch for |e1i| < ε0 (rad, m)
    K1: list[float] = dc.field(
        default_factory=lambda: [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2], metadata=PER_JOINT
    )  # K1 of eq. (13)
    K2: list[float] = dc.field(
        default_factory=lambda: [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2], metadata=PER_JOINT
    )  # K2 of eq. (13)
    s_m: float = 5.0  # N(e1) = 1 + (2 s_m/π) atan(s_n ‖e1‖^s_r) of eq. (13)
    s_n: float = 2.0  # see s_m
    s_r: float = 3.0  # see s_m; >= 1

    def validate(self, prefix: str = "controller.", n: int | None = None) -> "SurfaceParams":
        odd_ratio(prefix, "m1", self.m1, "n1", self.n1, relation=">")
        odd_ratio(prefix, "p", self.p, "q", self.q, relation="<")
        positive(prefix + "eps0", self.eps0)
        n = n_joints(n, self.K1, self.K2)
        joint_vector(prefix + "K1", self.K1, n, rule="positive")
        joint_vector(prefix + "K2", self.K2, n, rule="positive")
        positive(prefix + "s_m", self.s_m)
        positive(prefix + "s_n", self.s_n)
        s_r = positive(prefix + "s_r", self.s_r)
        if s_r < 1:
            raise ParameterError(prefix + "s_r", "must be >= 1 (Ṅ(e1) is unbounded at e1 = 0 otherwise)", s_r)
        return self


@dc.dataclass
class PPCParams(SurfaceParams):
    """Every gain of the adaptive fixed-time PPC controller (eqs. 26-32, Table 2) and its
    options. Defaults are Table 2 and the paper's full controller."""

    eps_N: float = 0.4  # ε_N of the adaptive term ĉmᵀΘ s/(2ε_N²), eqs. (28), (31)
    alpha1: float = 9 / 7  # σ2 = (α1/2)(1 + sgn(‖s‖ − 1)) of eq. (28)
    beta1: float = 9 / 13  # the exponent of sig^β1(s), eq. (28)
    gamma1: float = 0.8  # γ1 of eq. (28)
    gamma2: float = 0.5  # γ2 of eq. (28)
    gamma3: float = 0.5  # γ3 of eq. (28)
    gamma5: float = 0.1  # γ5 of u_s, eq. (29)
    chi: float = 0.3  # G(s) = 1 + χ − χ exp(−v1 ‖s‖^k) of eq. (30)
    v1: float = 5.0  # see chi
    k: int = 3  # see chi
    Gamma4: list[float] = dc.field(
        default_factory=lambda: [1.2, 2.5, 3.0, 2.2, 2.0, 1.8, 2.2], metadata=PER_JOINT
    )  # Γ4, the barrier's gain, eq. (28)
    eta: list[float] = dc.field(default_factory=lambda: [0.8, 0.8, 2.0])  # η of ĉm's law, eq. (31)
    zeta: list[float] = dc.field(default_factory=lambda: [0.01, 0.01, 0.01])  # ζ (leakage) of eq. (31)
    b1: float = 1.0  # b1 of Ω's law, eq. (32)
    b2: float = 0.5  # b2 of eq. (32)
    b3: float = 2.2  # b3 of eq. (32)
    b4: float = 0.15  # b4 of eq. (32) (b4 < 2 b3: ‖Ω‖ only shrinks, docs/paper/reading.md, 3)
    Omega0: float = 1e-4  # dead-zone radius of eq. (32)
    # ---- options ------------------------------------------------------------------
    ppc_term: bool = True  # tan-type PPC term of eq. (28); False is the paper's AFSMTC
    compensator: bool = True  # u_s of eq. (29) and Ω of eq. (32); False removes u_s whole
    chat_init: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # ĉm(0)
    Omega_init: list[float] = dc.field(default_factory=lambda: [0.0] * 7, metadata=PER_JOINT)  # Ω(0)
    ueq_with_N: bool = True  # keep N(e1) on the K-terms of u_eq (eq. 24); False = eq. (27) as printed
    omega_sigma2_from: str = "s"  # σ2 of eq. (32) from ‖s‖ ("s") or from ‖Ω‖ ("Omega")
    # Numerical treatment of the barrier (docs/paper/reading.md, 4): |z| is clamped to 1 − margin inside
    # tan(πz/2), capping the barrier gain at ~0.64 Γ4/margin. 1e-4: the tightest value of the
    # barrier-margin study at which every run of the reproduction gives the same max |z| at its
    # accuracy and 10x tighter (<= 3.5e-4 relative); claims are decided in the margin's limit.
    barrier_margin: float = 1e-4

    def validate(self, prefix: str = "controller.", n: int | None = None) -> "PPCParams":
        """Checks every field for a model of ``n`` joints (default: the per-joint fields'
        length) and returns ``self``; the first bad field raises ParameterError with its dotted
        key (``prefix`` + name) and what it allows. A controller's own parameter dataclass has
        the same method, which the scenario (``Scenario.validate``) calls with the model's n."""
        n = n_joints(n, self.K1, self.K2, self.Gamma4)
        SurfaceParams.validate(self, prefix, n)
        for name in ("eps_N", "gamma1", "gamma2", "gamma3", "gamma5", "chi", "v1", "b1", "b2", "b3", "b4", "Omega0"):
            positive(prefix + name, getattr(self, name))
        a1 = finite(prefix + "alpha1", self.alpha1)
        if not a1 > 1:
            raise ParameterError(prefix + "alpha1", "must be > 1", self.alpha1)
        in_open_interval(prefix + "beta1", self.beta1, 0.0, 1.0)
        positive_int(prefix + "k", self.k)
        joint_vector(prefix + "Gamma4", self.Gamma4, n, rule="positive")
        vector(prefix + "eta", self.eta, 3, rule="positive")
        vector(prefix + "zeta", self.zeta, 3, rule="positive")
        vector(prefix + "chat_init", self.chat_init, 3, rule="nonnegative")
        joint_vector(prefix + "Omega_init", self.Omega_init, n)
        for name in ("ppc_term", "compensator", "ueq_with_N"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(prefix + name, "must be true or false", getattr(self, name))
        if self.omega_sigma2_from not in ("s", "Omega"):
            raise ParameterError(prefix + "omega_sigma2_from", "must be 's' or 'Omega'", self.omega_sigma2_from)
        in_open_interval(prefix + "barrier_margin", self.barrier_margin, 0.0, 0.5)
        return self


@dc.dataclass
class DisturbanceParams:
    """d(t)_i = scale · Σ_k amplitude[i][k] sin(frequency[i][k] t)  (N·m, or N on a prismatic
    joint; rad/s), Section 4: n rows of K terms, or one row for every joint."""

    enabled: bool = True  # false: no disturbance
    scale: float = 1.0  # multiplies every amplitude (>= 0; robustness studies)
    # N·m (N), n rows of K terms (Section 4)
    amplitude: list[list[float]] = dc.field(
        default_factory=lambda: [
            [0.03, 0.005],
            [0.03, 0.005],
            [0.01, 0.002],
            [0.01, 0.001],
            [0.02, 0.002],
            [0.01, 0.001],
            [0.02, 0.003],
        ],
        metadata=PER_JOINT_ROWS,
    )
    # rad/s, the amplitudes' shape
    frequency: list[list[float]] = dc.field(
        default_factory=lambda: [
            [1.0, 200 * math.pi],
            [2.0, 200 * math.pi],
            [1.0, 200 * math.pi],
            [2.0, 200 * math.pi],
            [1.0, 200 * math.pi],
            [3.0, 200 * math.pi],
            [3.0, 200 * math.pi],
        ],
        metadata=PER_JOINT_ROWS,
    )

    def arrays(self, n: int, prefix: str = "disturbance.") -> tuple[np.ndarray, np.ndarray]:
        """(scaled amplitudes, frequencies), n×K each; zero amplitudes when not enabled."""
        if not self.enabled:
            try:
                a, w = (
                    joint_rows(prefix + "amplitude", self.amplitude, n),
                    joint_rows(prefix + "frequency", self.frequency, n),
                )
            except ParameterError:  # rows for another model: no disturbance all the same
                return np.zeros((n, 1)), np.zeros((n, 1))
            return 0.0 * a, w
        a = joint_rows(prefix + "amplitude", self.amplitude, n)
        w = joint_rows(prefix + "frequency", self.frequency, n)
        if w.shape != a.shape:
            raise ParameterError(
                prefix + "frequency", f"must have the amplitude's shape {a.shape[0]}x{a.shape[1]}", list(w.shape)
            )
        return float(self.scale) * a, w

    def validate(self, prefix: str = "disturbance.", n: int | None = None) -> "DisturbanceParams":
        if not isinstance(self.enabled, bool):
            raise ParameterError(prefix + "enabled", "must be true or false", self.enabled)
        nonnegative(prefix + "scale", self.scale)
        if self.enabled:
            rows = self.amplitude if isinstance(self.amplitude, (list, tuple)) else []
            nested = bool(rows) and isinstance(rows[0], (list, tuple))
            self.arrays(n if n is not None else (len(rows) if nested else 1), prefix)
        return self


@dc.dataclass
class ActuatorParams:
    """Actuator limits u_max of eq. (8) (N·m, or N on a prismatic joint), one per joint or one
    number for every joint; ``None`` (YAML ``null``) = healthy, no saturation; in a scenario,
    ``model`` takes the model file's effort limits (``ffsm.models.limits``). Section 4.2:
    [60, 50, 35, 25, 25, 20, 30]."""

    # N·m (N); null: healthy; `model`: the model file's effort limits (read when the scenario loads)
    u_max: list[float] | None = dc.field(default=None, metadata=PER_JOINT)

    def limits(self, prefix: str = "actuators.", n: int | None = None) -> np.ndarray | None:
        """u_max as n positive finite numbers (None when healthy); a bad value raises
        ParameterError naming ``prefix`` + ``u_max``. The one rule for u_max: ``validate``
        and ``ActuatorSaturation`` call it."""
        if self.u_max is None:
            return None
        return joint_vector(prefix + "u_max", self.u_max, n_joints(n, self.u_max), rule="positive")

    def validate(self, prefix: str = "actuators.", n: int | None = None) -> "ActuatorParams":
        self.limits(prefix, n)
        return self


PAPER_U_MAX = [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]


#: controller.adaptation's values (the sampled controller's states: ``ffsm.systems.sampled``)
ADAPTATIONS = ("discrete", "continuous")


def check_sampling(sample_period, compute_delay, prefix: str = "controller.", adaptation=None):
    """The sampled-data controller's period T (None = continuous, else > 0), delay d in [0, T]
    (0 when continuous) and ``adaptation`` (None, or one of discrete | continuous, only with a
    period). Returns the adaptation in force: None when continuous, else the given one or
    "discrete"."""
    delay = finite(prefix + "compute_delay", compute_delay)
    if sample_period is None:
        if delay != 0.0:
            raise ParameterError(prefix + "compute_delay", f"must be 0 unless {prefix}sample_period is set", delay)
        if adaptation is not None:
            raise ParameterError(
                prefix + "adaptation",
                f"must be null unless {prefix}sample_period is set (the continuous controller has no samples)",
                adaptation,
            )
        return None
    T = positive(prefix + "sample_period", sample_period)
    if not 0.0 <= delay <= T:
        raise ParameterError(prefix + "compute_delay", f"must lie in [0, sample_period = {T:g}]", delay)
    if adaptation is None:
        return "discrete"
    if not isinstance(adaptation, str) or adaptation not in ADAPTATIONS:
        raise ParameterError(prefix + "adaptation", f"must be one of {', '.join(ADAPTATIONS)}", adaptation)
    return adaptation


def check_initial_error(name: str, e1_0: Sequence[float], rho_0: Sequence[float]) -> None:
    """The PPC premise: every |e1i(0)| < ρi(0)."""
    e = np.abs(np.asarray(e1_0, float))
    r = np.asarray(rho_0, float)
    bad = np.flatnonzero(~(e < r))
    if bad.size:
        i = int(bad[0])
        raise ParameterError(
            name,
            f"initial error must lie inside the initial bound, |e1_{i + 1}(0)| < rho(0) = {r[i]:g} rad",
            float(e[i]),
        )
