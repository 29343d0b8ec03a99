"""Shared skeleton of the second-order regulators: input ``estimated_state`` [x1, x2], outputs
``actuation`` (u) and ``sliding_variable`` (s), both direct-feedthrough from the state."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, Context, LeafSystem


class SecondOrderRegulator(LeafSystem):
    """Subclasses implement ``_law(x1, x2) -> (u, s)`` (plain floats, called every evaluation)."""

    def __init__(self, name: str):
        super().__init__()
        self._x = self.DeclareVectorInputPort("estimated_state", 2)
        self.DeclareVectorOutputPort("actuation", 1, self._calc_actuation)
        self.DeclareVectorOutputPort("sliding_variable", 1, self._calc_sliding_variable)
        self.set_name(name)

    def _law(self, x1: float, x2: float) -> tuple[float, float]:  # pragma: no cover - abstract
        raise NotImplementedError

    def _calc_actuation(self, context: Context, output: BasicVector) -> None:
        x = self._x.Eval(context)
        output.SetAtIndex(0, self._law(float(x[0]), float(x[1]))[0])

    def _calc_sliding_variable(self, context: Context, output: BasicVector) -> None:
        x = self._x.Eval(context)
        output.SetAtIndex(0, self._law(float(x[0]), float(x[1]))[1])
