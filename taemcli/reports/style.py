"""Shared look of the PDF reports: page size, fonts, guidance colours and labels, page footers.

Nothing here computes anything from results; it only fixes how they look, so that every page of
every report draws a guidance in the same colour and with the same name.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from matplotlib.figure import Figure, SubFigure

PAGE_SIZE_IN: tuple[float, float] = (11.69, 8.27)
"""A4 landscape, inches."""
FOOTER_HEIGHT: float = 0.035
"""Height of the footer band at the bottom of every page, as a fraction of the page height."""

RC_PARAMS: dict[str, Any] = {
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 8.0,
    "figure.titlesize": 13.0,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.4,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.framealpha": 0.85,
    # Type 3 fonts (matplotlib's default) keep the text extractable by PDF readers such as pypdf;
    # its embedded TrueType (42) fonts carry width tables that pypdf refuses to read.
    "pdf.fonttype": 3,
}
"""Matplotlib settings used inside ``matplotlib.rc_context`` while a report is drawn."""

GUIDANCE_COLORS: dict[str, str] = {
    "cpcs": "#1f77b4",  # blue
    "shuttle": "#d95f02",  # orange
}
"""Fixed colours of the known guidance systems (the same in every report)."""
FALLBACK_COLORS: tuple[str, ...] = ("#1b9e77", "#7570b3", "#e7298a", "#66a61e", "#a6761d", "#666666")
"""Colours given, in order, to guidance names without a fixed colour."""

GUIDANCE_LABELS: dict[str, str] = {
    "cpcs": "CPCS",
    "shuttle": "Shuttle TAEM",
}
"""Display names of the known guidance systems."""

REFERENCE_COLOR: str = "0.15"
"""Colour of reference profiles (qbar reference)."""
LIMIT_COLOR: str = "0.45"
"""Colour of constraint limits and targets."""
RUNWAY_COLOR: str = "0.2"
"""Colour of the runway bar."""

PHASE_LABELS: dict[str, dict[int, str]] = {
    "cpcs": {0: "acquisition", 1: "HAC", 2: "pre-final"},
    "shuttle": {0: "S-turn", 1: "acquisition", 2: "heading alignment", 3: "prefinal"},
}
"""Names of the ``phase`` codes of the trajectory logs, per guidance (a plan's ``phase_names`` wins)."""

STAGE_LABELS: dict[int, str] = {
    0: "stage 0: none (inside tolerance)",
    1: "stage 1: qbar level",
    2: "stage 2: HAC final radius R_F",
    3: "stage 3: speedbrake",
    4: "low energy: terminal brake",
    5: "low energy: pre-final",
}
"""Labels of the CPCS corrector stages logged in the ``stage`` column of the cycle log."""
STAGE_MARKERS: dict[int, str] = {0: "x", 1: "o", 2: "s", 3: "^", 4: "v", 5: "P"}
"""Marker of each corrector stage."""


def guidance_colors(names: Iterable[str]) -> dict[str, str]:
    """Colour of every guidance name: fixed for known names, then the fallback cycle.

    Parameters
    ----------
    names : iterable of str
        Guidance names in report order.

    Returns
    -------
    dict of str to str
        Matplotlib colour of each name.
    """
    colors: dict[str, str] = {}
    free = iter(FALLBACK_COLORS * 4)
    for name in names:
        if name in colors:
            continue
        colors[name] = GUIDANCE_COLORS.get(name.lower()) or next(free, "0.3")
    return colors


def guidance_label(name: str) -> str:
    """Display name of a guidance (``'cpcs'`` -> ``'CPCS'``); unknown names are shown as they are."""
    return GUIDANCE_LABELS.get(name.lower(), name)


def phase_labels(guidance: str, override: Mapping[Any, Any] | None = None) -> dict[int, str]:
    """Names of a guidance's phase codes: the defaults of :data:`PHASE_LABELS`, then ``override``.

    Parameters
    ----------
    guidance : str
        Guidance name.
    override : mapping, optional
        Phase code (int, or its text) to name, e.g. ``plan[guidance]["phase_names"]``.

    Returns
    -------
    dict of int to str
        Known names; codes without a name are shown as ``phase k``.
    """
    names = dict(PHASE_LABELS.get(guidance.lower(), {}))
    for key, value in (override or {}).items():
        try:
            names[int(key)] = str(value)
        except (TypeError, ValueError):
            continue
    return names


def stage_label(stage: int) -> str:
    """Legend label of a corrector stage."""
    return STAGE_LABELS.get(stage, f"stage {stage}")


def stage_marker(stage: int) -> str:
    """Marker of a corrector stage."""
    return STAGE_MARKERS.get(stage, "D")


def new_page(title: str | None = None, *, constrained: bool = True) -> SubFigure:
    """A blank landscape page: a content area above a footer strip.

    Parameters
    ----------
    title : str, optional
        Page title (``suptitle`` of the content area).
    constrained : bool
        Use the constrained layout engine (axes, titles and ``loc="outside ..."`` legends of the
        content area placed automatically).

    Returns
    -------
    matplotlib.figure.SubFigure
        The content area; draw on it (``subplots``, ``legend``, ``text``) and save
        ``page.figure``.  The report writer writes the footer in the strip below it.
    """
    import matplotlib.pyplot as plt  # the backend was chosen by the report module

    fig = plt.figure(figsize=PAGE_SIZE_IN, layout="constrained" if constrained else None)
    engine: Any = fig.get_layout_engine()
    if engine is not None:
        engine.set(h_pad=0.05, w_pad=0.06, hspace=0.0, wspace=0.0)
    fig.subfigures(2, 1, height_ratios=(1.0 - FOOTER_HEIGHT, FOOTER_HEIGHT))
    content = fig.subfigs[0]
    if title:
        content.suptitle(title, fontweight="bold")
    return content


def add_footer(fig: Figure, left: str, page: int, n_pages: int) -> None:
    """Write the footer line (provenance on the left, page number on the right) on a page.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The page (made by :func:`new_page`: the footer goes in its last subfigure).
    left : str
        Text of the left part of the footer.
    page, n_pages : int
        This page's number (from 1) and the page count.
    """
    strip: Figure | SubFigure = fig.subfigs[-1] if fig.subfigs else fig
    y = 0.45 if fig.subfigs else FOOTER_HEIGHT * 0.45
    strip.text(0.012, y, left, fontsize=7, color="0.35", ha="left", va="center")
    strip.text(0.988, y, f"page {page} of {n_pages}", fontsize=7, color="0.35", ha="right", va="center")


def footer_text(provenance: Mapping[str, str]) -> str:
    """Short provenance line for the page footers (campaign, config hash, revision)."""
    parts = ["taemcli nominal report"]
    for key, label in (("campaign", "campaign"), ("config_hash", "config"), ("git_revision", "rev")):
        value = provenance.get(key)
        if value and value != "n/a":
            parts.append(f"{label} {str(value)[:16]}")
    return "  |  ".join(parts)
