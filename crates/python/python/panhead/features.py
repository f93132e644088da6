"""Features of windowed SAWP signals (paper §5.1.2–5.1.3): Table 3, Table 4 and the
steady arms found on ``Rt_stag``. Inputs are window values on one grid (by default 5 m
windows every 1.25 m), as ``panhead.rt_stag(..., positions=...)`` and the ``windows``
of ``panhead.simulate`` give them."""

from ._panhead import detect_steady_arms, table3, table4

__all__ = ["detect_steady_arms", "table3", "table4"]
