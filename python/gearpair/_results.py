"""The results of ``gearpair.study`` and ``gearpair.sweep``: small objects
with documented attributes over the native figures, SI units with the
units as metadata (``units``), and ``to_pandas()`` (pandas is imported
there only). Each is also a read-only mapping of the native figures
(``result["cases"]``), bitwise those of the command line's files."""
from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np


class _Figures(Mapping[str, Any]):
    """A read-only mapping of the native figures."""

    def __init__(self, raw: dict[str, Any]) -> None:
        self._raw = raw

    def __getitem__(self, key: str) -> Any:
        return self._raw[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._raw)

    def __len__(self) -> int:
        return len(self._raw)

    def __repr__(self) -> str:
        return f"<gearpair.{type(self).__name__}: {', '.join(self._raw)}>"

    @property
    def settings(self) -> dict[str, Any]:
        """The settings as the run used them (unset ones resolved, in SI
        units), the model parameters under "params"."""
        return dict(self._raw["settings"])

    @property
    def wall_time_s(self) -> float:
        """Wall time of the run [s]."""
        return float(self._raw["wall_time_s"])


class StudyResult(_Figures):
    """The figures of ``gearpair.study``.

    Attributes
    ----------
    channels : list[str]
        The six accelerations (the FMU's output names), in the order of
        every per-channel array.
    units : dict[str, str]
        SI unit of each channel ("m/s2", "rad/s2").
    cases : dict[str, dict]
        Per case ("A".."D"): "sigma" and "sigma_ci95_half_width" (arrays
        over ``channels``, SI), "sigma_samples" [realisation, channel],
        "seeds", "realisations", "converged", "psd_frequency" [Hz], "psd"
        [channel, bin] ((unit)^2/Hz), "f_mesh_mean" [Hz], "snippet" (a time
        history) and the other statistics.
    te_sigma_scan : list[dict]
        Case A at larger random transmission error: "te.sigma" [m], "sigma".
    step_study : dict or None
        The RK4 step-size study (None when not run).
    calibrated : dict or None
        Cases A and C at the te.sigma of Table 4's rise (None when not run).
    friction_ablation : list[dict]
        Cases A and C with each other friction direction (empty when not run).
    t_load : float
        Load torque of every case [N m].
    natural_frequencies : numpy.ndarray
        Undamped natural frequencies of the pair [Hz].
    settings : dict
        What ran: "calibration" and "ablation" are True only if they ran.
    """

    @property
    def channels(self) -> list[str]:
        return list(self._raw["channels"])

    @property
    def units(self) -> dict[str, str]:
        return dict(zip(self._raw["channels"], self._raw["channel_units"]))

    @property
    def cases(self) -> dict[str, dict[str, Any]]:
        return dict(self._raw["cases"])

    @property
    def te_sigma_scan(self) -> list[dict[str, Any]]:
        return list(self._raw["te_sigma_scan"])

    @property
    def step_study(self) -> dict[str, Any] | None:
        s = self._raw["step_study"]
        return None if s is None else dict(s)

    @property
    def calibrated(self) -> dict[str, Any] | None:
        c = self._raw["calibrated"]
        return None if c is None else dict(c)

    @property
    def friction_ablation(self) -> list[dict[str, Any]]:
        return list(self._raw["friction_ablation"])

    @property
    def t_load(self) -> float:
        return float(self._raw["t_load"])

    @property
    def natural_frequencies(self) -> np.ndarray:
        return np.asarray(self._raw["natural_frequencies"])

    def to_pandas(self) -> Any:
        """A DataFrame with one row per (case, channel): sigma,
        sigma_ci95_half_width (SI, the channel's unit in column "unit" and in
        ``df.attrs["units"]``), realisations and converged."""
        import pandas as pd

        rows = []
        for name, c in self._raw["cases"].items():
            for k, ch in enumerate(self._raw["channels"]):
                rows.append(
                    {
                        "case": name,
                        "channel": ch,
                        "sigma": float(c["sigma"][k]),
                        "sigma_ci95_half_width": float(c["sigma_ci95_half_width"][k]),
                        "unit": self._raw["channel_units"][k],
                        "realisations": int(c["realisations"]),
                        "converged": bool(c["converged"]),
                    }
                )
        df = pd.DataFrame(rows)
        df.attrs["units"] = self.units
        return df


# The sweep.csv columns that are not figures of METRICS: their SI name, unit and the CSV's scale (CSV = SI x scale).
_PLAIN = {
    "speed_set_rpm": ("speed_set", "rad/s", 30.0 / math.pi),
    "f_mesh_hz": ("f_mesh", "Hz", 1.0),
    "iso_ratio_N": ("iso_ratio", "", 1.0),
    "iso_kv": ("iso_kv", "", 1.0),
}


class SweepResult(_Figures):
    """The figures of ``gearpair.sweep``.

    Attributes
    ----------
    directions : list[str]
        The curves run: "up" and "down", or "independent" (empty for
        ``linear_only``).
    units : dict[str, str]
        SI unit of each figure of :meth:`curve` ("" for a ratio).
    iso : dict
        ISO 6336-1 method B: "n_e1" (the resonance speed) [rpm], "f_e1" [Hz]
        and the other figures, "ranges" in pinion rpm.
    modes : dict
        "held" and "free": "frequency_hz", "mesh_share", the mesh mode.
    seeds : numpy.ndarray
        The realisations' seeds.
    settings : dict
        The settings as run ("settle" resolved) [SI, speeds in rpm].

    ``result["curves"]`` holds sweep.csv's columns as the CSV names them
    (bitwise its numbers); :meth:`curve` and :meth:`to_pandas` give them in
    SI units, named without units.
    """

    @property
    def directions(self) -> list[str]:
        return list(self._raw.get("curves", {}))

    @property
    def iso(self) -> dict[str, Any]:
        return dict(self._raw["iso"])

    @property
    def modes(self) -> dict[str, Any]:
        return dict(self._raw["modes"])

    @property
    def seeds(self) -> np.ndarray:
        return np.asarray(self._raw.get("seeds", np.zeros(0, dtype=np.uint32)))

    def _si(self) -> dict[str, tuple[str, str, float]]:
        """CSV column -> (SI name, SI unit, the CSV's scale: CSV value = SI value x scale)."""
        si = dict(_PLAIN)
        for m in self._raw.get("metrics", []):
            if m["name"] == "speed":
                unit = "rad/s"
            elif m["unit"] == "um":
                unit = "m"
            else:
                unit = m["unit"].replace("^", "").replace(" ", ".")
            si[m["column"]] = (m["name"], unit, m["scale"])
            si[m["column"] + "_ci95"] = (m["name"] + "_ci95", unit, m["scale"])
        return si

    @property
    def units(self) -> dict[str, str]:
        units = {name: unit for name, unit, _ in self._si().values()}
        units["iso_range"] = ""
        return units

    def curve(self, direction: str) -> dict[str, np.ndarray]:
        """The figures of one curve ("up", "down" or "independent") per
        speed, in SI units (``units``), named without units."""
        curves = self._raw.get("curves", {})
        if direction not in curves:
            raise ValueError(f"direction: {direction!r} was not run; this sweep has {sorted(curves) or 'no curve'}")
        si = self._si()
        out: dict[str, np.ndarray] = {}
        for col, values in curves[direction].items():
            if col in si:
                name, _, scale = si[col]
                out[name] = np.asarray(values) / scale
            else:
                out[col] = np.asarray(values)
        return out

    def to_pandas(self) -> Any:
        """A DataFrame with one row per (direction, speed): every figure of
        :meth:`curve` in SI units (``df.attrs["units"]``)."""
        import pandas as pd

        frames = [pd.DataFrame({"direction": d, **self.curve(d)}) for d in self.directions]
        df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
        df.attrs["units"] = self.units
        return df
