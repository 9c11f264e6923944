"""Compiled-core warm-up: fly a tiny case once so that numba compiles (or loads) its code.

Every compiled function of :mod:`taemcli.core` is declared ``@njit(cache=True, ...)``: the first call in
a process compiles it (tens of seconds for the whole core on a cold cache) and writes the machine
code next to the module in ``__pycache__`` (``*.nbi`` index, ``*.nbc`` code); later processes load
it from there in about a second.  A campaign command calls :func:`warm_up_compiled_core` once in
the coordinator, before it starts worker processes, so that the workers load the cache instead of
each compiling the same code at the same time.

Notes
-----
numba's cache does not notice edits to a *called* function in another module (only to the cached
function's own file); after editing the core, delete stale caches with
``find . -name '*.nb[ic]' -delete``.
"""

from __future__ import annotations

import importlib.util
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

DEFAULT_CAMPAIGN = Path(__file__).resolve().parents[1] / "campaigns" / "nominal.yaml"
"""The campaign flown when none is given: the Table 1 nominal case of the repository."""

WARM_UP_T_MAX_S = 10.0
"""Flight time of the warm-up flight, s: enough to call every compiled entry point once."""


def available_guidance_names() -> list[str]:
    """Registered guidance systems whose module exists (one may still be being written).

    Returns
    -------
    list of str
        Names in registry order.
    """
    from taemcli.guidance.registry import guidance_names

    return [n for n in guidance_names() if importlib.util.find_spec(f"taemcli.guidance.{n}") is not None]


def tiny_time_limit(t_max_s: float, step_s: float) -> float:
    """A time limit near ``t_max_s`` half-way between two integration steps.

    ``closed_loop.fly_segment`` checks the time limit only after a step and ends a cycle at
    ``t_end - 1e-9``: when the limit falls on a step boundary and the accumulated time lands a hair
    below it (``9.99999999999998`` for 10 s at 0.1 s steps), the flight loop never ends.  Half a
    step off a boundary the last step always crosses the limit.

    Parameters
    ----------
    t_max_s, step_s : float
        Wanted limit and the simulation step, s.

    Returns
    -------
    float
        ``(floor(t_max_s / step_s) + 0.5) * step_s``.
    """
    return (math.floor(t_max_s / step_s) + 0.5) * step_s


def warm_up_compiled_core(
    campaign: Any | None = None,
    guidances: Sequence[str] | None = None,
    t_max_s: float = WARM_UP_T_MAX_S,
) -> float:
    """Fly a tiny case with each guidance once, so that every compiled function is compiled (or
    loaded from numba's on-disk cache) and the cache is written for the processes that follow.

    The tiny case is the campaign's nominal case with its time limit cut to ``t_max_s``: the
    first guidance cycle already runs the full CPCS predictor and cascade corrector, the truth
    flight segment and the guidance laws, which is every compiled entry point that a flight
    calls.  The flight ends on its time limit; its result is discarded.

    Parameters
    ----------
    campaign : Campaign, optional
        Campaign whose nominal case is flown; by default ``campaigns/nominal.yaml`` of the
        repository (:data:`DEFAULT_CAMPAIGN`).
    guidances : sequence of str, optional
        Guidance systems to warm up; by default every available one
        (:func:`available_guidance_names`).
    t_max_s : float
        Flight time of the tiny case, s.

    Returns
    -------
    float
        Wall time of the warm-up, s (about 1 s per process with a warm cache; tens of seconds
        when numba compiles).

    Raises
    ------
    FileNotFoundError
        No campaign is given and the default campaign file is missing.
    KeyError
        An unknown guidance name.
    """
    t0 = time.perf_counter()
    from taemcli.campaigns.flight_case import build_case, evaluate, fly_case
    from taemcli.core.closed_loop import SIM_DT, SIM_T_MAX

    if campaign is None:
        from taemcli.model import load_campaign

        if not DEFAULT_CAMPAIGN.is_file():
            raise FileNotFoundError(f"warm-up campaign {DEFAULT_CAMPAIGN} not found; pass a campaign")
        campaign = load_campaign(DEFAULT_CAMPAIGN)
    names = list(guidances) if guidances is not None else available_guidance_names()
    for name in names:
        case = build_case(campaign)
        case.sim[SIM_T_MAX] = min(float(case.sim[SIM_T_MAX]), tiny_time_limit(t_max_s, float(case.sim[SIM_DT])))
        result, _ = fly_case(campaign, name, case)
        evaluate(result, case, campaign)
    return time.perf_counter() - t0
