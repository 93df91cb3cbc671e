"""wipinch: pinch fabric by wiping deformation, from Python.

The paper's mechanics with margins (:func:`analyze`), the planar strip simulator
(:func:`simulate`, with its frames as NumPy arrays), Monte Carlo success rates (:func:`sweep`)
and the pinch sequence for a two-gripper hand (:func:`plan`): the library crates of the
``wipinch`` CLI, called directly. Quantities are strings with a unit, as on the command line
(``"6cm"``, ``"0.06gf*cm2/cm"``), or floats in SI (metres, newtons, kilograms). Bad input raises
``ValueError`` with the CLI's message. See docs/python.md.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

from ._wipinch import (
    CONTACT_STATES,
    MODELS,
    Analysis,
    Fabric,
    Outcome,
    Plan,
    RunFile,
    States,
    Trajectory,
    __version__,
    analyze,
    plan,
    simulate,
    sweep_rows as _sweep_rows,
)

__all__ = [
    "CONTACT_STATES",
    "MODELS",
    "Analysis",
    "Fabric",
    "Outcome",
    "Plan",
    "RunFile",
    "States",
    "SweepTable",
    "Trajectory",
    "__version__",
    "analyze",
    "fabrics",
    "plan",
    "simulate",
    "sweep",
]


def fabrics() -> List[str]:
    """The names of the embedded catalogue's fabrics (``wipinch fabrics``)."""
    return Fabric.names()


class SweepTable(list):
    """The success-rate table of a sweep: one dict per row (fabric, L, l), as the ``"rows"`` of
    ``wipinch sweep --json``; each row's ``"cells"`` hold one dict per strip length."""

    model: str

    def __init__(self, rows: List[Dict[str, Any]], model: str) -> None:
        super().__init__(rows)
        self.model = model

    def to_pandas(self) -> Any:
        """The table in long form, one row per cell (fabric, L, l, strip length), as a pandas
        DataFrame. Needs pandas (not a dependency of wipinch)."""
        try:
            import pandas as pd  # type: ignore[import-untyped, unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("SweepTable.to_pandas needs pandas: pip install pandas") from e
        records = []
        for row in self:
            for cell in row["cells"]:
                ci = cell.get("ci95") or [None, None]
                records.append(
                    {
                        "fabric": row["fabric"],
                        "pinch_length_cm": row["pinch_length_cm"],
                        "l_cm": row["l_cm"],
                        "eq15_strip_length_cm": row["eq15_strip_length_cm"],
                        "strip_length_cm": cell["strip_length_cm"],
                        "trials": cell["trials"],
                        "successes": cell["successes"],
                        "failed": sum(cell["failed"].values()),
                        "success_rate": cell.get("success_rate"),
                        "ci95_low": ci[0],
                        "ci95_high": ci[1],
                    }
                )
        return pd.DataFrame.from_records(records)


def sweep(
    scenario: Optional[Any] = None,
    *,
    strip_lengths: Any,
    fabrics: Optional[Any] = None,
    pinch_lengths: Optional[Any] = None,
    finger_gaps: Optional[Any] = None,
    finger_travels: Optional[Any] = None,
    model: Optional[str] = None,
    segment_length: Optional[Any] = None,
    trials: int = 10,
    seed: int = 1,
    jobs: Optional[int] = None,
    deterministic: bool = False,
    cv_mu2: Optional[Any] = None,
    cv_mu1: Optional[Any] = None,
    cv_bending_rigidity: Optional[Any] = None,
    cv_areal_weight: Optional[Any] = None,
    placement_sd: Optional[Any] = None,
    cut_sd: Optional[Any] = None,
) -> SweepTable:
    """Monte Carlo success rates of the pinch trial over a grid of conditions, as
    ``wipinch sweep --json``: ``trials`` trials per cell (fabric x L x l x strip length) with
    scattered parameters, seeded per trial (the table does not depend on ``jobs``). Runs on
    ``jobs`` threads (default: the machine's cores) without the GIL; Ctrl-C stops it between
    trials and raises ``KeyboardInterrupt``."""
    model_name, rows = _sweep_rows(
        scenario,
        strip_lengths=strip_lengths,
        fabrics=fabrics,
        pinch_lengths=pinch_lengths,
        finger_gaps=finger_gaps,
        finger_travels=finger_travels,
        model=model,
        segment_length=segment_length,
        trials=trials,
        seed=seed,
        jobs=jobs,
        deterministic=deterministic,
        cv_mu2=cv_mu2,
        cv_mu1=cv_mu1,
        cv_bending_rigidity=cv_bending_rigidity,
        cv_areal_weight=cv_areal_weight,
        placement_sd=placement_sd,
        cut_sd=cut_sd,
    )
    return SweepTable(rows, model_name)
