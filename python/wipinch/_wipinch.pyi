"""Type stubs of the native module (python/src/*.rs)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "CONTACT_STATES",
    "MODELS",
    "Analysis",
    "Fabric",
    "Outcome",
    "Plan",
    "RunFile",
    "States",
    "Trajectory",
    "__version__",
    "analyze",
    "plan",
    "simulate",
    "sweep_rows",
]

__version__: str
#: The contact states' names; ``States.contacts`` holds their indices.
CONTACT_STATES: List[str]
#: The physics a trial can run on (``model=``).
MODELS: List[str]

#: A quantity: a string with a unit (``"6cm"``, ``"0.5N"``) or a float in SI (m, N, kg, rad).
_Quantity = Union[str, float]
#: A path to a file.
_Path = Union[str, "PathLike[str]"]
#: A fabric: a ``Fabric`` or a catalogue name.
_FabricLike = Union["Fabric", str]

@final
class Fabric:
    """A fabric with the friction of its setup: a catalogue name, or a fabric TOML with one
    ``[[fabric]]`` table, with keyword overrides (units as strings, or floats in SI:
    ``areal_weight`` in kg/m², ``bending_rigidity`` in N·m²/m, ``width`` in m)."""

    def __new__(
        cls,
        name: Optional[str] = None,
        *,
        file: Optional[_Path] = None,
        mu1: Optional[Union[float, str]] = None,
        mu2: Optional[Union[float, str]] = None,
        areal_weight: Optional[_Quantity] = None,
        bending_rigidity: Optional[_Quantity] = None,
        width: Optional[_Quantity] = None,
    ) -> Fabric: ...
    @staticmethod
    def names() -> List[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def mu1(self) -> float: ...
    @property
    def mu2(self) -> float: ...
    @property
    def areal_weight_g_per_cm2(self) -> float: ...
    @property
    def bending_rigidity_gf_cm2_per_cm(self) -> float: ...
    @property
    def width_cm(self) -> float: ...
    @property
    def thickness_mm(self) -> Optional[float]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...

@final
class Analysis:
    """The paper's Eqs. 6–17 for one fabric and hand: every check with its margin."""

    @property
    def feasible(self) -> bool: ...
    @property
    def fabric(self) -> str: ...
    @property
    def margins(self) -> Dict[str, float]: ...
    @property
    def checks(self) -> List[Dict[str, Any]]: ...
    @property
    def buckling_load_gf(self) -> float: ...
    @property
    def contact_length_cm(self) -> float: ...
    @property
    def required_strip_length_cm(self) -> float: ...
    @property
    def min_strip_length_cm(self) -> float: ...
    @property
    def optimal_pinch_length_cm(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

def analyze(
    fabric: Optional[_FabricLike] = None,
    *,
    pinch_length: Optional[_Quantity] = None,
    strip_length: Optional[_Quantity] = None,
    finger_mass: Optional[_Quantity] = None,
    press_force: Optional[_Quantity] = None,
    hold_force: Optional[_Quantity] = None,
) -> Analysis: ...

@final
class Outcome:
    """What a trial found."""

    @property
    def formed(self) -> bool: ...
    @property
    def stands(self) -> bool: ...
    @property
    def peak_height_before_mm(self) -> float: ...
    @property
    def peak_height_after_mm(self) -> float: ...
    @property
    def end_slip_mm(self) -> Tuple[float, float]: ...
    @property
    def collapse_phase(self) -> Optional[str]: ...
    @property
    def floor_mu_needed(self) -> Optional[float]: ...
    @property
    def pinch(self) -> Optional[Dict[str, Any]]: ...
    @property
    def sim_time_s(self) -> float: ...
    @property
    def steps(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...

@final
class States:
    """States of a run as arrays, time first: T states, N nodes, P pads; SI units."""

    #: (T,) float64 [s]
    t_s: npt.NDArray[np.float64]
    #: T phase names: press, wipe, open, release, settle (insert, close, lift in a trial that pinches)
    phase: List[str]
    #: (T, N, 2) float64 [m]: x, z of each node (the table is z = 0)
    nodes_m: npt.NDArray[np.float64]
    #: (T, N) uint8: indices into CONTACT_STATES
    contacts: npt.NDArray[np.uint8]
    #: (T, P, 2) float64 [m]: centre of each pad's bottom face
    pad_center_m: npt.NDArray[np.float64]
    #: (T, P) float64 [N]
    pad_normal_force_n: npt.NDArray[np.float64]
    #: (T, P) float64 [N], along +x
    pad_tangential_force_n: npt.NDArray[np.float64]
    #: (T, P) bool
    pad_in_contact: npt.NDArray[np.bool_]
    #: steps only: (T, N, 2) float64 [N]: the floor's [normal +z, tangential +x] force on each node
    floor_forces_n: Optional[npt.NDArray[np.float64]]
    #: steps only: (T, N, 2) float64 [N]: the pads' [normal −z, tangential +x] force on each node
    pad_forces_n: Optional[npt.NDArray[np.float64]]
    #: steps only: (T,) float64 [s]
    step_s: Optional[npt.NDArray[np.float64]]
    def __len__(self) -> int: ...

@final
class RunFile:
    """A whole run, as ``wipinch simulate --out`` writes it."""

    @staticmethod
    def read(path: _Path) -> RunFile: ...
    def write(self, path: _Path) -> None: ...
    @property
    def outcome(self) -> Outcome: ...
    @property
    def model(self) -> str: ...
    @property
    def scenario(self) -> Dict[str, Any]: ...
    @property
    def params(self) -> Dict[str, Any]: ...
    @property
    def pad_names(self) -> List[str]: ...
    @property
    def frames(self) -> States: ...
    @property
    def steps(self) -> States: ...

def simulate(
    scenario: Optional[_Path] = None,
    *,
    model: Optional[str] = None,
    fabric: Optional[_FabricLike] = None,
    strip_length: Optional[_Quantity] = None,
    pinch_length: Optional[_Quantity] = None,
    finger_travel: Optional[_Quantity] = None,
    finger_gap: Optional[_Quantity] = None,
    segment_length: Optional[_Quantity] = None,
    plan: Optional[Union["Plan", _Path]] = None,
) -> RunFile: ...

@final
class Trajectory:
    """A joint trajectory: P points, J joints (m, rad and their rates)."""

    joint_names: List[str]
    #: (P,) float64 [s]
    time_s: npt.NDArray[np.float64]
    #: (P, J) float64
    positions: npt.NDArray[np.float64]
    #: (P, J) float64
    velocities: npt.NDArray[np.float64]
    #: (P, J) float64
    accelerations: npt.NDArray[np.float64]

@final
class Plan:
    """The pinch sequence (a)–(h): choices, checks, verdicts, stages, trajectory."""

    @property
    def feasible(self) -> bool: ...
    @property
    def checks(self) -> List[Dict[str, Any]]: ...
    @property
    def margins(self) -> Dict[str, float]: ...
    @property
    def choices(self) -> Dict[str, Any]: ...
    @property
    def verdicts(self) -> Dict[str, Any]: ...
    @property
    def stages(self) -> List[Dict[str, Any]]: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def trajectory(self) -> Optional[Trajectory]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def write(self, path: _Path) -> None: ...
    def to_csv(self, rate_hz: float = 100.0) -> str: ...

def plan(
    fabric: Optional[_FabricLike] = None,
    *,
    hand: Optional[_Path] = None,
    at: Optional[Union[str, Sequence[_Quantity]]] = None,
    available_length: Optional[_Quantity] = None,
    pinch_length: Optional[_Quantity] = None,
    finger_gap: Optional[_Quantity] = None,
    press_force: Optional[_Quantity] = None,
    hold_force: Optional[_Quantity] = None,
    params: Optional[Union[Dict[str, Any], _Path]] = None,
    hand_control: Optional[str] = None,
    model: Optional[str] = None,
    trials: int = 20,
    seed: int = 1,
    segment_length: Optional[_Quantity] = None,
    jobs: Optional[int] = None,
    force: bool = False,
) -> Plan: ...

def sweep_rows(
    scenario: Optional[_Path] = None,
    *,
    strip_lengths: Union[str, Sequence[_Quantity]],
    fabrics: Optional[Union[_FabricLike, Sequence[_FabricLike]]] = None,
    pinch_lengths: Optional[Union[str, Sequence[_Quantity]]] = None,
    finger_gaps: Optional[Union[str, Sequence[_Quantity]]] = None,
    finger_travels: Optional[Union[str, Sequence[_Quantity]]] = None,
    model: Optional[str] = None,
    segment_length: Optional[_Quantity] = None,
    trials: int = 10,
    seed: int = 1,
    jobs: Optional[int] = None,
    deterministic: bool = False,
    cv_mu2: Optional[Union[float, str]] = None,
    cv_mu1: Optional[Union[float, str]] = None,
    cv_bending_rigidity: Optional[Union[float, str]] = None,
    cv_areal_weight: Optional[Union[float, str]] = None,
    placement_sd: Optional[_Quantity] = None,
    cut_sd: Optional[_Quantity] = None,
) -> Tuple[str, List[Dict[str, Any]]]: ...
