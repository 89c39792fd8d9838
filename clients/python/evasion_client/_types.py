# SPDX-License-Identifier: Apache-2.0
"""Plain Python values in and out of the service: enums, frozen dataclasses, conversions.

Requests are built from plain values: points as (x, y) pairs (tuples, lists, or a numpy
array of shape (n, 2)), speeds as floats, enums as the Enum members below or their names
("SEQ_GREC", "seq-grec", "ALGORITHM_SEQ_GREC" are the same). Answers come back as frozen
dataclasses of floats, ints, tuples and the enums. Input that cannot become a request
(a point that is not a pair, a speed that is not a number, an unknown enum name) raises
InvalidArgument naming the field before anything is sent; value limits (0 < u_min <
u_max < 1, counts, ...) are the server's and come back from it with their field.
Thread-safe: everything here is a pure function or an immutable value.
"""

import dataclasses
import enum
import numbers
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

from evasion_client._errors import InvalidArgument
from evasion_client._proto import evasion as pb


class _NamedEnum(str, enum.Enum):
    """An enum whose values are the schema's names without their prefix ("SEQ_GREC")."""

    @classmethod
    def parse(cls, value, field: str):
        """The member `value` names: a member, or a name in any case, with - or _, with or
        without the schema's prefix. Anything else raises InvalidArgument naming `field`."""
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            name = value.strip().upper().replace("-", "_")
            prefix = _PREFIX[cls] + "_"
            if name.startswith(prefix):
                name = name[len(prefix):]
            if name in cls.__members__:
                return cls.__members__[name]
        names = ", ".join(m.value for m in cls)
        raise InvalidArgument(f"{field} must be one of {names} (got {value!r})", field)

    def wire(self) -> str:
        """The schema's enum value name (ALGORITHM_SEQ_GREC)."""
        if self.value == "AUTO":
            return f"{_PREFIX[type(self)]}_UNSPECIFIED"
        return f"{_PREFIX[type(self)]}_{self.value}"

    @classmethod
    def from_wire(cls, number: int, proto_enum, unspecified):
        """The member for a wire number; `unspecified` for 0 (or a newer server's value)."""
        name = proto_enum.Name(number) if number in proto_enum.values() else ""
        short = name[len(_PREFIX[cls]) + 1:]
        if short == "UNSPECIFIED" and "AUTO" in cls.__members__:
            return cls.AUTO  # PlanMethod: the schema's 0 means automatic
        return cls.__members__.get(short, unspecified)


class Algorithm(_NamedEnum):
    """ComputeStrategy's algorithm (docs/model.md); EXACT is the default."""
    EXACT = "EXACT"
    SEQ_GREC = "SEQ_GREC"
    GREEDY = "GREEDY"
    RANDOM_SAMPLING = "RANDOM_SAMPLING"
    EXHAUSTIVE = "EXHAUSTIVE"


class Pursuit(_NamedEnum):
    """The pursuer's motion: MANHATTAN (the paper's, the default) or EUCLIDEAN."""
    MANHATTAN = "MANHATTAN"
    EUCLIDEAN = "EUCLIDEAN"


class PlanMethod(_NamedEnum):
    """PlanCapture's method: AUTO (EXACT when it fits the limits, else HEURISTIC)."""
    AUTO = "AUTO"
    EXACT = "EXACT"
    HEURISTIC = "HEURISTIC"


_PREFIX = {Algorithm: "ALGORITHM", Pursuit: "PURSUIT", PlanMethod: "PLAN_METHOD"}


Point = Tuple[float, float]
PointsLike = Union[Sequence[Sequence[float]], Any]  # or a numpy array of shape (n, 2)


# --- input conversion -----------------------------------------------------------------

def _number(value, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgument(f"{field} must be a number (got {value!r})", field)
    return float(value)


def _point(value, field: str) -> "pb.Point":
    try:
        n = len(value)
    except TypeError:
        n = -1
    if n != 2:
        raise InvalidArgument(f"{field} must be an (x, y) pair (got {value!r})", field)
    return pb.Point(x=_number(value[0], f"{field}.x"), y=_number(value[1], f"{field}.y"))


def _points(values, field: str):
    shape = getattr(values, "shape", None)
    if shape is not None and (len(shape) != 2 or shape[1] != 2) and not (
            len(shape) == 1 and shape[0] == 0):
        raise InvalidArgument(f"{field} must have shape (n, 2) (got {tuple(shape)})", field)
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidArgument(f"{field} must be a sequence of (x, y) pairs", field)
    return [_point(p, f"{field}[{i}]") for i, p in enumerate(values)]


def _floats(values, field: str):
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidArgument(f"{field} must be a sequence of numbers", field)
    return [_number(v, f"{field}[{i}]") for i, v in enumerate(values)]


def _count(value, field: str) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise InvalidArgument(f"{field} must be a non-negative integer (got {value!r})", field)
    return int(value)


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One ComputeStrategy request (compute_many's items; a dict of these keys works too)."""
    evaders: PointsLike
    u_min: float
    u_max: float
    pursuer: Point = (0.0, 0.0)
    algorithm: Union[Algorithm, str] = Algorithm.EXACT
    pursuit: Union[Pursuit, str] = Pursuit.MANHATTAN
    delta: float = 0.0
    seed: int = 0
    seq_grec_max_passes: int = 0
    include_intercepts: bool = True


def strategy_request(evaders, u_min, u_max, pursuer=(0.0, 0.0), algorithm=Algorithm.EXACT,
                     pursuit=Pursuit.MANHATTAN, delta=0.0, seed=0, seq_grec_max_passes=0,
                     include_intercepts=True) -> "pb.ComputeStrategyRequest":
    return pb.ComputeStrategyRequest(
        pursuer=_point(pursuer, "pursuer"), evaders=_points(evaders, "evaders"),
        u_min=_number(u_min, "u_min"), u_max=_number(u_max, "u_max"),
        algorithm=Algorithm.parse(algorithm, "algorithm").wire(),
        pursuit=Pursuit.parse(pursuit, "pursuit").wire(), delta=_number(delta, "delta"),
        seed=_count(seed, "seed"),
        seq_grec_max_passes=_count(seq_grec_max_passes, "seq_grec_max_passes"),
        include_intercepts=bool(include_intercepts))


def scenario_request(item) -> "pb.ComputeStrategyRequest":
    """A compute_many item (Scenario, mapping of its fields, or a request) as a request."""
    if isinstance(item, pb.ComputeStrategyRequest):
        return item
    if isinstance(item, Scenario):
        return strategy_request(**{f.name: getattr(item, f.name)
                                   for f in dataclasses.fields(Scenario)})
    if isinstance(item, Mapping):
        known = {f.name for f in dataclasses.fields(Scenario)}
        unknown = sorted(set(item) - known)
        if unknown:
            raise InvalidArgument(f"unknown scenario field {unknown[0]!r}", unknown[0])
        missing = [k for k in ("evaders", "u_min", "u_max") if k not in item]
        if missing:
            raise InvalidArgument(f"scenario lacks {missing[0]!r}", missing[0])
        return strategy_request(**item)
    raise InvalidArgument(
        f"a scenario must be a Scenario or a mapping (got {type(item).__name__})", "")


def intercept_time_request(evaders, speeds, pursuer=(0.0, 0.0), pursuit=Pursuit.MANHATTAN,
                           u_min=None, u_max=None, include_intercepts=True):
    r = pb.InterceptTimeRequest(
        pursuer=_point(pursuer, "pursuer"), evaders=_points(evaders, "evaders"),
        speeds=_floats(speeds, "speeds"), pursuit=Pursuit.parse(pursuit, "pursuit").wire(),
        include_intercepts=bool(include_intercepts))
    if u_min is not None:
        r.u_min = _number(u_min, "u_min")
    if u_max is not None:
        r.u_max = _number(u_max, "u_max")
    return r


def upper_bound_request(n, u_min, u_max, area, delta_x=0.0, delta_y=0.0, n_max=None,
                        area_max=None, area_min=None, include_curve=False, curve_points=0):
    r = pb.UpperBoundRequest(
        n=_count(n, "n"), u_min=_number(u_min, "u_min"), u_max=_number(u_max, "u_max"),
        area=_number(area, "area"), delta_x=_number(delta_x, "delta_x"),
        delta_y=_number(delta_y, "delta_y"), include_curve=bool(include_curve),
        curve_points=_count(curve_points, "curve_points"))
    if n_max is not None:
        r.n_max = _count(n_max, "n_max")
    if area_max is not None:
        r.area_max = _number(area_max, "area_max")
    if area_min is not None:
        r.area_min = _number(area_min, "area_min")
    return r


def capture_tour_request(evaders, u_min, u_max, fast, pursuer=(0.0, 0.0), max_passes=0,
                         include_intercepts=True, time_limit_seconds=0.0):
    if isinstance(fast, (str, bytes)) or not isinstance(fast, Iterable):
        raise InvalidArgument("fast must be a sequence of booleans, one per evader", "fast")
    return pb.CaptureTourRequest(
        pursuer=_point(pursuer, "pursuer"), evaders=_points(evaders, "evaders"),
        u_min=_number(u_min, "u_min"), u_max=_number(u_max, "u_max"),
        fast=[bool(f) for f in fast], max_passes=_count(max_passes, "max_passes"),
        include_intercepts=bool(include_intercepts),
        time_limit_seconds=_number(time_limit_seconds, "time_limit_seconds"))


def plan_capture_request(pursuers, evaders, u_min, u_max, pursuit=Pursuit.MANHATTAN,
                         speeds=(), method=PlanMethod.AUTO, seed=0):
    return pb.PlanCaptureRequest(
        pursuers=_points(pursuers, "pursuers"), evaders=_points(evaders, "evaders"),
        u_min=_number(u_min, "u_min"), u_max=_number(u_max, "u_max"),
        pursuit=Pursuit.parse(pursuit, "pursuit").wire(), speeds=_floats(speeds, "speeds"),
        method=PlanMethod.parse(method, "method").wire(),
        seed=_count(seed, "seed"))


# --- answers --------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Intercept:
    """One capture: absolute time, stage time T_k^{k-1}, point, the evader's speed."""
    time: float
    stage_time: float
    point: Point
    speed: float
    evader_index: int
    above: bool


@dataclasses.dataclass(frozen=True)
class StrategyResult:
    """ComputeStrategy's answer: the evaders' speeds (request order) and the capture time."""
    speeds: Tuple[float, ...]
    total_time: float
    intercepts: Tuple[Intercept, ...]
    proven_optimal: bool
    algorithm_used: Algorithm
    pursuit: Pursuit
    optimality_note: str
    samples: int
    frontier_max: int
    passes: int
    compute_seconds: float


@dataclasses.dataclass(frozen=True)
class InterceptTimeResult:
    total_time: float
    intercepts: Tuple[Intercept, ...]
    pursuit: Pursuit
    compute_seconds: float


@dataclasses.dataclass(frozen=True)
class BoundParts:
    """T(n_max) = T_{n_max} + T_{n_min}^{n_max} + T_{n_min} (the upper-bound theorem)."""
    n_max: int
    t_nmax: float
    t_transition: float
    t_nmin: float
    total: float


@dataclasses.dataclass(frozen=True)
class UpperBoundResult:
    n_max_star: int
    bound: float
    n_max_argmax: int
    bound_argmax: float
    n_max_star_real: float
    at_star: BoundParts
    at_argmax: BoundParts
    at_n_max: Optional[BoundParts]  # None unless the request set n_max
    curve: Tuple[BoundParts, ...]
    compute_seconds: float


@dataclasses.dataclass(frozen=True)
class CaptureTourResult:
    order: Tuple[int, ...]
    t_fast: float
    t_transition: float
    t_slow: float
    total_time: float
    simulated_total_time: float
    intercepts: Tuple[Intercept, ...]
    compute_seconds: float
    n_fast: int
    fast_optimal: bool
    slow_optimal: bool


@dataclasses.dataclass(frozen=True)
class PursuerPlan:
    pursuer_index: int
    order: Tuple[int, ...]
    speeds: Tuple[float, ...]
    total_time: float
    intercepts: Tuple[Intercept, ...]
    worst_case_time: float


@dataclasses.dataclass(frozen=True)
class PlanResult:
    plans: Tuple[PursuerPlan, ...]
    makespan: float
    proven_optimal: bool
    lower_bound: float
    method_used: PlanMethod
    compute_seconds: float
    worst_case_makespan: float
    worst_case_ratio: float
    optimality_note: str
    nodes_explored: int
    frontiers_kept: int
    construction_makespan: float
    heuristic_makespan: float
    construction_seconds: float
    search_seconds: float
    exact_seconds: float


def _intercepts(msgs) -> Tuple[Intercept, ...]:
    return tuple(Intercept(i.time, i.stage_time, (i.point.x, i.point.y), i.speed,
                           i.evader_index, i.above) for i in msgs)


def _parts(p) -> BoundParts:
    return BoundParts(p.n_max, p.t_nmax, p.t_transition, p.t_nmin, p.total)


def strategy_result(r) -> StrategyResult:
    return StrategyResult(
        tuple(r.speeds), r.total_time, _intercepts(r.intercepts), r.proven_optimal,
        Algorithm.from_wire(r.algorithm_used, pb.Algorithm, Algorithm.EXACT),
        Pursuit.from_wire(r.pursuit, pb.Pursuit, Pursuit.MANHATTAN), r.optimality_note,
        r.samples, r.frontier_max, r.passes, r.compute_seconds)


def intercept_time_result(r) -> InterceptTimeResult:
    return InterceptTimeResult(r.total_time, _intercepts(r.intercepts),
                               Pursuit.from_wire(r.pursuit, pb.Pursuit, Pursuit.MANHATTAN),
                               r.compute_seconds)


def upper_bound_result(r) -> UpperBoundResult:
    return UpperBoundResult(
        r.n_max_star, r.bound, r.n_max_argmax, r.bound_argmax, r.n_max_star_real,
        _parts(r.at_star), _parts(r.at_argmax),
        _parts(r.at_n_max) if r.HasField("at_n_max") else None,
        tuple(_parts(p) for p in r.curve), r.compute_seconds)


def capture_tour_result(r) -> CaptureTourResult:
    return CaptureTourResult(
        tuple(r.order), r.t_fast, r.t_transition, r.t_slow, r.total_time,
        r.simulated_total_time, _intercepts(r.intercepts), r.compute_seconds, r.n_fast,
        r.fast_optimal, r.slow_optimal)


def plan_result(r) -> PlanResult:
    plans = tuple(PursuerPlan(p.pursuer_index, tuple(p.order), tuple(p.speeds), p.total_time,
                              _intercepts(p.intercepts), p.worst_case_time) for p in r.plans)
    method = PlanMethod.from_wire(r.method_used, pb.PlanMethod, PlanMethod.AUTO)
    return PlanResult(
        plans, r.makespan, r.proven_optimal, r.lower_bound, method, r.compute_seconds,
        r.worst_case_makespan, r.worst_case_ratio, r.optimality_note, r.nodes_explored,
        r.frontiers_kept, r.construction_makespan, r.heuristic_makespan,
        r.construction_seconds, r.search_seconds, r.exact_seconds)
