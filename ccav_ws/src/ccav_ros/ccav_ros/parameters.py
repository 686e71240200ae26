"""Parameter declaration for every CCAV node: from the one table, with one validation callback.

`declare(node, name)` declares a parameter of ``ccav_ros.parameter_table.TABLE`` (the row of
the node's name) with an rcl_interfaces ParameterDescriptor: its description (with units), its
type (that of the default), a FloatingPointRange / IntegerRange when the row has a min or max,
and read_only (most parameters are read once at start-up; rcl itself refuses to change them).
The node adds only run-time hooks: `check`, `on_change` (called with the new value after a
change was accepted), the default of a FROM_SCENARIO row, or a `max` known only at start-up.

Each node gets one on-set-parameters callback (`NodeParameters`, made on the first
`declare`): it checks the per-parameter `check` functions, then the node's guards (whole-change
checks: the cell controller's model, ccav_ros.security's "security on: parameters are fixed").
A refusal answers with its reason, is counted (`refused` by parameter; on /diagnostics as
rejected_parameter_change once the node attached its DiagnosticCounters) and logged. Range
and type errors are refused by rcl before the callback, also with a reason; a bad value in a
parameter file fails the node's start with that reason.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.node import Node
from rclpy.parameter import Parameter

from ccav_ros.parameter_table import FROM_SCENARIO, spec

INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1
LOG_THROTTLE_S = 5.0

Check = Callable[[Any], "str | None"]  # a reason to refuse the value, or None
Guard = Callable[[list[Parameter]], "str | None"]  # a reason to refuse the whole change, or None


def _parameter_type(default: Any) -> int:
    if isinstance(default, bool):
        return Parameter.Type.BOOL.value
    if isinstance(default, int):
        return Parameter.Type.INTEGER.value
    if isinstance(default, float):
        return Parameter.Type.DOUBLE.value
    if isinstance(default, str):
        return Parameter.Type.STRING.value
    if isinstance(default, Sequence) and all(isinstance(v, str) for v in default):
        return Parameter.Type.STRING_ARRAY.value
    raise TypeError(f"no parameter type for a default of type {type(default).__name__}")


def descriptor(
    name: str,
    default: Any,
    description: str,
    *,
    min: float | None = None,
    max: float | None = None,
    read_only: bool = True,
    constraints: str = "",
) -> ParameterDescriptor:
    """The ParameterDescriptor of `declare` (ranges are inclusive, no step)."""
    kind = _parameter_type(default)
    result = ParameterDescriptor(
        name=name,
        type=kind,
        description=description,
        read_only=read_only,
        additional_constraints=constraints,
    )
    if min is not None or max is not None:
        if kind == Parameter.Type.DOUBLE.value:
            result.floating_point_range = [
                FloatingPointRange(
                    from_value=float("-inf") if min is None else float(min),
                    to_value=float("inf") if max is None else float(max),
                    step=0.0,
                )
            ]
        elif kind == Parameter.Type.INTEGER.value:
            result.integer_range = [
                IntegerRange(
                    from_value=INT64_MIN if min is None else int(min),
                    to_value=INT64_MAX if max is None else int(max),
                    step=0,
                )
            ]
        else:
            raise TypeError(f"{name}: a range needs an integer or float parameter")
    return result


class NodeParameters:
    """One node's parameter checks, behind its single on-set-parameters callback."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self._checks: dict[str, Check] = {}
        self._appliers: dict[str, Callable[[Any], None]] = {}
        self._guards: list[Guard] = []
        self.refused: Counter[str] = Counter()
        self.diagnostics = None  # a ccav_ros.diagnostics.DiagnosticCounters, once the node has one
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._after_set)

    def declare(
        self,
        name: str,
        *,
        default: Any = None,
        max: float | None = None,
        check: Check | None = None,
        on_change: Callable[[Any], None] | None = None,
        constraints: str = "",
    ) -> Any:
        # a node declaring another node's table rows names it (the router's warm standby)
        row = spec(getattr(self._node, "PARAMETER_TABLE_NODE", self._node.get_name()), name)
        if (row.default == FROM_SCENARIO) != (default is not None):
            raise TypeError(
                f"{name}: a default is given exactly for the table's FROM_SCENARIO rows"
            )
        if max is not None and row.max is not None:
            raise TypeError(f"{name}: the table already bounds it (max {row.max})")
        value = row.default if default is None else default
        if check:
            self._checks[name] = check
        if on_change:
            self._appliers[name] = on_change
        return self._node.declare_parameter(
            name,
            value,
            descriptor(
                name,
                value,
                row.description,
                min=row.min,
                max=row.max if max is None else max,
                read_only=row.read_only,
                constraints=constraints,
            ),
        ).value

    def guard(self, guard: Guard) -> None:
        """Add a whole-change check, run after the per-parameter ones."""
        self._guards.append(guard)

    def _on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        reason = next(
            (
                f"{p.name}: {r}"
                for p in parameters
                if p.name in self._checks
                for r in [self._checks[p.name](p.value)]
                if r
            ),
            None,
        )
        reason = reason or next(
            (r for guard in self._guards for r in [guard(parameters)] if r), None
        )
        if reason is None:
            return SetParametersResult(successful=True)
        self.refused.update(p.name for p in parameters)
        if self.diagnostics is not None:
            self.diagnostics.increment("rejected_parameter_change")
        self._node.get_logger().warn(
            f"refused a parameter change: {reason}", throttle_duration_sec=LOG_THROTTLE_S
        )
        return SetParametersResult(successful=False, reason=reason)

    def _after_set(self, parameters: list[Parameter]) -> None:
        for p in parameters:
            if p.name in self._appliers:
                self._appliers[p.name](p.value)


def parameters_of(node: Node) -> NodeParameters:
    """The node's NodeParameters (made, with its callback, on the first call)."""
    if not isinstance(getattr(node, "_ccav_parameters", None), NodeParameters):
        node._ccav_parameters = NodeParameters(node)
    return node._ccav_parameters


def declare(node: Node, name: str, **options) -> Any:
    """Declare `name` on `node` from the parameter table, with its checks (see
    NodeParameters.declare); returns its value (the parameter file's or the default)."""
    return parameters_of(node).declare(name, **options)


def positive(value: float) -> str | None:
    """A Check: refuses values <= 0 (a range cannot exclude its lower bound)."""
    return None if value > 0 else "must be > 0"


def at_least(bound: float, name: str) -> Check:
    """A check: refuses values below `bound` (the value of parameter `name`)."""
    return lambda value: None if value >= bound else f"must be >= {name} ({bound:g})"


def one_of(choices: Sequence[str]) -> Check:
    """A Check: refuses strings outside `choices`."""
    return lambda value: (
        None if value in choices else f"must be one of {tuple(choices)}, not {value!r}"
    )
