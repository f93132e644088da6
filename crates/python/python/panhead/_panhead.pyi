"""Typed signatures of panhead's native module (SI units; arrays 1-D C-contiguous float64)."""

from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
#: The study's SAWP band (Hz), from the strip's modes: 10.0–35.3.
DEFAULT_BAND: Tuple[float, float]
#: Most samples one signal may have.
MAX_SAMPLES: int

Array = npt.NDArray[np.float64]
Scenario = Union[str, Mapping[str, Any]]

def sawp(signal: Array, dt: float, band: Tuple[float, float] = (5.0, 50.0),
         dj: float = 1 / 12, padding: str = "minimal") -> Array:
    """Scale-averaged wavelet power per sample (units²); `dt` in s, `band` in Hz."""

def cwt(signal: Array, dt: float, band: Tuple[float, float] = (5.0, 50.0),
        dj: float = 1 / 12, padding: str = "minimal"
        ) -> Tuple[npt.NDArray[np.complex128], Array, Array]:
    """`(W, scales_s, frequencies_hz)`, `W` of shape (scales, samples)."""

@overload
def rt_stag(right: Array, left: Array, dt: float, *, band: Tuple[float, float] = ...,
            dj: float = ..., positions: None = ..., window: float = ...,
            overlap: float = ..., section: Optional[Tuple[float, float]] = ...) -> Array:
    """`log10(SAWP_right / SAWP_left)` per sample."""
@overload
def rt_stag(right: Array, left: Array, dt: float, *, band: Tuple[float, float] = ...,
            dj: float = ..., positions: Array, window: float = ...,
            overlap: float = ..., section: Optional[Tuple[float, float]] = ...
            ) -> Tuple[Array, Array]:
    """`(window_centres_m, rt)` over distance windows of the positions (m)."""

def window_means(values: Array, positions: Array, *, window: float = 5.0,
                 overlap: float = 0.75, section: Optional[Tuple[float, float]] = None
                 ) -> Tuple[Array, Array]:
    """`(window_centres_m, means)` over distance windows of the positions (m)."""

def detect_steady_arms(rt: Array, first_centre: float, *, min_prominence: float = 0.15,
                       min_width: float = 10.0, spacing: float = 1.25,
                       span: Optional[float] = None,
                       teeth: Optional[float] = None) -> list[dict[str, Any]]: ...

def table3(strips: Mapping[str, Tuple[Array, Array]], *, extremum_prominence: float = 0.2,
           spacing: float = 1.25) -> dict[str, float]: ...

def table4(leading: Tuple[Array, Array], trailing: Tuple[Array, Array],
           arms: Sequence[Union[int, Mapping[str, Any]]], st_amp: float,
           st_ct: float) -> dict[str, npt.NDArray[Any]]: ...

def strip_mass(leading: tuple[Array, Array], trailing: tuple[Array, Array],
               dt: float) -> dict[str, Any]: ...

def simulate(speed_kmh: Optional[float] = None, *, scenario: Optional[Scenario] = None,
             seed: Optional[int] = None, index: int = 0,
             config: Optional[Union[str, Mapping[str, Any]]] = None,
             st_amp: Optional[float] = None, st_ct: Optional[float] = None,
             keep_signals: bool = False) -> dict[str, Any]: ...

def generate(out: Union[str, PathLike[str]], scenario: Scenario, speed_kmh: float,
             count: int, *, seed: int = 1, threads: Optional[int] = None,
             keep_signals: bool = False,
             progress: Optional[Callable[[int, int], Any]] = None) -> dict[str, Any]: ...

def infer(recording: Union[str, PathLike[str]], models: Union[str, PathLike[str]], *,
          columns: Optional[Mapping[str, str]] = None,
          supports: Optional[Array] = None) -> dict[str, Any]: ...
