"""GearPair from Python: the stochastic spur-gear-pair model of GearPair.fmu.

- ``parameters()``, ``inputs()``, ``outputs()``: the registry of the model's
  variables, under the FMU's names;
- ``simulate(duration, interval, params=None, outputs=None, inputs=None)``:
  one run as numpy arrays, bitwise the command line's ``gearpair simulate``
  and the FMU's outputs for the same parameters and seed;
- ``static_te(t_in=2340.7, points=256, params=None)``: the loaded static
  transmission error over a mesh cycle with the tip relief of ``params``, as
  ``gearpair static-te``;
- ``study(..., client=None)``: the paper's Monte Carlo study as ``gearpair
  study`` runs it, on every core here, or with its realisations as tasks of
  a ``dask.distributed`` client; the figures are bitwise the same either way;
- ``sweep(..., client=None)``: the speed sweep as ``gearpair sweep`` runs it,
  locally or with its tasks (a directed leg, or an independent speed, of
  one realisation) on a Dask client; sweep.csv's figures bitwise.

Bad parameters and settings raise ``ValueError`` with the command line's
messages; a run that diverges raises ``RuntimeError``.
"""
from __future__ import annotations

from . import _native
from ._native import __version__, inputs, outputs, parameters, simulate, static_te

__all__ = ["__version__", "parameters", "inputs", "outputs", "simulate", "static_te", "study", "sweep"]


def study(*, client=None, progress=True, **settings):
    """The paper's study; the settings are those of ``gearpair study``.

    ``settings`` are keyword arguments of ``gearpair._native.study``:
    params, out, command and the rows of the study's settings table
    (docs/settings.md; the signature with every keyword, its type and
    default is in ``gearpair/__init__.pyi``): cases, realisations,
    min_realisations, tol, duration, discard, interval, seed, t_in, nperseg,
    step_study, calibration, ablation, te_sigma_scan; their defaults, the
    command line's, are in ``gearpair._native.STUDY_DEFAULTS``.

    client: a ``dask.distributed.Client``. Without it the realisations run
    on every core of this machine (rayon); with it each realisation is a
    Dask task (``gearpair._dask.run_task``), so the study spreads over the
    cluster's workers, and a worker that dies has its tasks run again by
    Dask. The study decides each batch from the ones before and aggregates
    the results in seed order, so the figures are bitwise those of the local
    run whichever way they ran.

    progress: True shows a progress bar (the command line's locally, a line
    per case on stderr with a client), False none, or a callable
    ``progress(label, done, total)`` called after each realisation.

    Returns a dict: "cases" ({"A": {...}, ...}: sigma, its 95 % CI
    half-width, sigma_samples, seeds, psd_frequency, psd, and the other
    statistics), "channels", "te_sigma_scan", "step_study", "t_load",
    "natural_frequencies", "settings" and more (see the README).
    """
    if client is None:
        return _native.study(progress=progress, **settings)
    from ._dask import Submitter

    return _native.study(progress=False, submit=Submitter(client, progress, "realisations"), **settings)


def sweep(*, client=None, progress=True, **settings):
    """The speed sweep; the settings are those of ``gearpair sweep``.

    ``settings`` are keyword arguments of ``gearpair._native.sweep``:
    params, linear_only, out, command and the rows of the sweep's settings
    table (docs/settings.md, ``gearpair/__init__.pyi``): from_rpm, to_rpm
    (``--from``, ``--to``), points, spacing ("lin", "log"), direction ("up",
    "down", "both", "independent"), cycles, settle, realisations, seed,
    t_in; their defaults, the command line's, are in
    ``gearpair._native.SWEEP_DEFAULTS``.

    client: a ``dask.distributed.Client``. Without it the sweep runs on
    every core of this machine (rayon); with it each task is a Dask task
    (``gearpair._dask.run_task``): for an independent sweep one speed of one
    realisation, for a directed one (up, down, both) a whole leg of one
    realisation, since each of its speeds starts from the one before. The
    tasks' results are aggregated in a fixed order in Rust, so the figures
    are bitwise those of the local run, also when Dask ran a task again
    after a worker died.

    progress: True shows a progress bar (the command line's locally, a line
    on stderr with a client), False none, or a callable
    ``progress("sweep", done, total)`` called after each task.

    Returns a dict: "curves" ({"up": {...}, "down": {...}} or
    {"independent": {...}}: sweep.csv's columns, numpy arrays bitwise those
    of the CSV, "iso_range" a list), "metrics" (name, column, unit and
    scale of each figure), "iso" (ISO 6336-1 method B: n_e1 and the other
    figures, "ranges" in pinion rpm), "deviations", "modes" ("held", "free":
    frequencies, mesh shares, the mesh mode), "seeds", "settings",
    "params", "grid_steps" (see the README).
    """
    if client is None:
        return _native.sweep(progress=progress, **settings)
    from ._dask import Submitter

    return _native.sweep(progress=False, submit=Submitter(client, progress, "tasks"), **settings)
