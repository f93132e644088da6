"""panhead: the stagger of overhead contact lines from pantograph strip accelerations.

The Python face of the panhead Rust workspace (Blanco et al. 2022, Mech. Mach. Theory
171:104742): the Morlet SAWP and ``Rt_stag`` of recordings, simulations of the EN 50318
catenary with a two-strip pantograph, Table 3 / Table 4 features, steady-arm detection
and datasets, at Rust speed on NumPy arrays.

Units are SI throughout: seconds, metres, m/s², km/h for speeds, Hz for bands. Arrays
are 1-D, C-contiguous ``float64``; anything else raises ``TypeError`` or ``ValueError``
naming the argument. Long calls release the GIL and stop on Ctrl-C
(``KeyboardInterrupt``). See ``docs/python.md``.
"""

from . import dataset, features
from ._panhead import (
    DEFAULT_BAND,
    MAX_SAMPLES,
    __version__,
    cwt,
    infer as _infer,
    rt_stag,
    sawp,
    simulate as _simulate,
    strip_mass,
    window_means,
)

__all__ = [
    "DEFAULT_BAND",
    "MAX_SAMPLES",
    "__version__",
    "cwt",
    "dataset",
    "features",
    "infer",
    "rt_stag",
    "sawp",
    "simulate",
    "strip_mass",
    "window_means",
]


def infer(recording, models, *, columns=None, supports=None):
    """Diagnoses a recording with the models of a finished ``panhead reproduce`` folder;
    the dict ``panhead infer --json`` prints.

    ``recording`` is a CSV, Parquet or ``.npy`` file (with its JSON sidecar) in the format
    of docs/recordings.md; ``columns`` renames its columns (``{"t_s": "time"}``);
    ``supports`` (m) gives the line's support positions. Keys: ``sections`` (per section
    the estimated ``st_amp_m`` and ``st_ct_m`` with their CV RMSE and 95 % intervals) and
    ``arms`` (per detected steady arm ``p_faulty`` and the F1/F2 decisions), with the
    recording's ``samples`` and ``sampling_hz``.
    """
    import os

    import numpy as np

    if supports is not None:
        supports = np.ascontiguousarray(supports, dtype=np.float64)
    return _infer(os.fspath(recording), os.fspath(models), columns=columns, supports=supports)


def simulate(speed_kmh=None, *, scenario=None, seed=None, index=0, config=None,
             st_amp=None, st_ct=None, keep_signals=False):
    """Runs and processes one simulation; returns its record as a dict.

    With ``scenario`` (``"sc1"``, ``"sc2"``, ``"sc3"``, a TOML file's path or a dict of
    its keys), the run is simulation ``index`` of the dataset that
    ``panhead dataset generate --scenario S --speed V --seed SEED`` makes (the same
    record, bit for bit; ``seed`` defaults to 1 as there). Without it, the run of
    ``panhead simulate``: ``config`` (a TOML path or dict, default the paper's run), then
    ``speed_kmh``, ``st_amp``, ``st_ct`` (m) and ``seed`` over it.

    Keys: ``conditions`` (speed, stagger, seed, disturbed arms), ``steady_arms`` (true
    positions, deviations, faults), ``detected``, ``table3`` (feature name → value),
    ``table4`` (columns as arrays: ``arm``, Table 4's features, ``faulty``), ``windows``
    (the columns of ``windows.csv``: ``x_m``, window SAWPs, ``rt_leading``,
    ``rt_trailing``) and ``signals`` (the columns of ``signals.csv`` when
    ``keep_signals``, else ``None``).
    """
    import numpy as np

    run = _simulate(speed_kmh, scenario=scenario, seed=seed, index=index, config=config,
                    st_amp=st_amp, st_ct=st_ct, keep_signals=keep_signals)
    table4 = run["table4"]
    for name, column in table4.items():
        dtype = np.int64 if name == "arm" else bool if name == "faulty" else np.float64
        table4[name] = np.asarray(column, dtype=dtype)
    return run
