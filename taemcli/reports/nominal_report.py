"""PDF review report of a nominal run: CPCS and Shuttle TAEM guidance on the nominal case.

:func:`write_nominal_report` writes ``report.pdf`` with the pages

1. title, provenance and the summary table (one column per guidance);
2. ground track in the runway frame with the planned HAC, runway, ALI and start point;
3. dynamic pressure against its reference and the qbar limits, against time (paper Fig. 6b);
4. altitude, energy height, speed and flight-path angle against range flown;
5. controls (alpha, bank, speedbrake, actual and commanded; paper Fig. 7), Mach, load factor, L/D;
6. the CPCS corrector log (range error, iterations, CPU time per cycle), when there is one.

The tables and derived series come from :mod:`taemcli.reports.nominal_data`; this module only
draws them.  Each guidance keeps its colour (:mod:`taemcli.reports.style`) on every page.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import partial
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from taemcli.reports import draw as G  # noqa: E402
from taemcli.reports import nominal_data as D  # noqa: E402
from taemcli.reports import style as S
from taemcli.reports.nominal_track import plot_ground_track  # noqa: E402
from taemcli.reports.pdf import write_pdf_pages  # noqa: E402

PageBuilder = Callable[[], Figure]
"""A function that draws one report page and returns its figure."""

QBAR_LIMIT_KEYS: tuple[tuple[str, str], ...] = (("qbar_min_pa", "qbar min"), ("qbar_max_pa", "qbar max"))
"""Plan keys of the dynamic-pressure limits and their labels."""
N_MAX_KEYS: tuple[str, ...] = ("n_max_g", "load_factor_max_g")
"""Plan keys accepted for the load-factor limit."""


# ----------------------------------------------------------------------------------------------
# Page 1: title, provenance, summary table
# ----------------------------------------------------------------------------------------------


def plot_title_page(
    table: pd.DataFrame,
    provenance: Mapping[str, str],
    names: list[str],
    colors: Mapping[str, str],
    success: Mapping[str, bool | None],
) -> Figure:
    """Title, provenance and summary table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`taemcli.reports.nominal_data.summary_table`.
    provenance : mapping of str to str
        From :func:`taemcli.reports.nominal_data.normalize_provenance`.
    names : list of str
        Guidance names (table columns).
    colors : mapping
        Colour of each guidance.
    success : mapping
        Success of each guidance, to colour the ``success`` row.

    Returns
    -------
    matplotlib.figure.Figure
        The page.
    """
    fig = S.new_page(constrained=False)
    campaign = provenance.get("campaign", D.MISSING)
    fig.text(0.5, 0.955, f"TAEM nominal report: {campaign}", ha="center", va="top", fontsize=16, fontweight="bold")
    versus = " against ".join(S.guidance_label(n) for n in names) or "no guidance"
    fig.text(0.5, 0.915, f"{versus} guidance, nominal case", ha="center", va="top", fontsize=11, color="0.25")

    # Provenance: label / value rows.
    rows = D.provenance_rows(provenance)
    ax_p = fig.add_axes((0.08, 0.68, 0.84, 0.18))
    ax_p.set_axis_off()
    ax_p.set_title("Provenance", loc="left", fontsize=10, fontweight="bold")
    line_h = min(0.2, 1.0 / max(len(rows), 1))
    for i, (label, value) in enumerate(rows):
        y = 1.0 - (i + 0.5) * line_h
        ax_p.text(0.0, y, label, transform=ax_p.transAxes, fontsize=9, color="0.3", va="center")
        ax_p.text(0.2, y, value, transform=ax_p.transAxes, fontsize=9, va="center", family="monospace")

    # Summary table: field | meaning | one column per guidance.
    ax_t = fig.add_axes((0.08, 0.085, 0.84, 0.565))
    ax_t.set_axis_off()
    ax_t.set_title("Summary at the ALI (final state minus ALI target, runway frame)", loc="left", fontsize=10,
                   fontweight="bold")  # fmt: skip
    n = max(len(names), 1)
    widths = [0.13, 0.33] + [0.54 / n] * len(names)
    col_in = widths[-1] * 0.84 * S.PAGE_SIZE_IN[0]
    wrap_chars = int(col_in * 72.0 / (8.0 * 0.55))
    cells: list[list[str]] = []
    for field, row in table.iterrows():
        values = [str(row[name]) for name in names]
        if field == "fail_reason":
            values = [D.wrap_cell(v, wrap_chars) for v in values]
        cells.append([str(field), str(row["meaning"]), *values])
    lines = [max(c.count("\n") + 1 for c in row) for row in cells]
    header = ["field", "meaning", *[f"{S.guidance_label(name)} ({name})" for name in names]]
    unit = min(0.055, 1.0 / (sum(lines) + 1.5))
    tab = ax_t.table(cellText=cells, colLabels=header, colWidths=widths, loc="upper center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8.0)
    for (r, c), cell in tab.get_celld().items():
        cell.set_edgecolor("0.75")
        cell.set_linewidth(0.5)
        cell.set_height(unit * (1.3 if r == 0 else lines[r - 1]))
        if c <= 1:
            cell.get_text().set_horizontalalignment("left")
            cell.PAD = 0.02
        if r == 0:
            cell.set_text_props(fontweight="bold")
            cell.set_facecolor("0.9")
            if c >= 2:
                cell.set_facecolor(colors[names[c - 2]])
                cell.set_text_props(color="white")
        elif c == 0:
            cell.set_text_props(family="monospace")
        elif cells[r - 1][0] == "success" and c >= 2:
            ok = success.get(names[c - 2])
            if ok is not None:
                cell.set_facecolor("#d8f0d8" if ok else "#f7d4d4")
                cell.set_text_props(fontweight="bold")
    return fig.get_figure(root=True)


# ----------------------------------------------------------------------------------------------
# Page 3: dynamic pressure
# ----------------------------------------------------------------------------------------------


def plot_qbar(
    names: list[str],
    trajectories: Mapping[str, pd.DataFrame],
    plan: Mapping[str, Mapping[str, Any]],
    colors: Mapping[str, str],
) -> Figure:
    """Dynamic pressure and its reference against time, one axes per guidance (paper Fig. 6b).

    The qbar limits are drawn when ``plan[guidance]`` has ``qbar_min_pa`` / ``qbar_max_pa``; the
    phase changes are marked and named (:func:`taemcli.reports.style.phase_labels`).
    """
    fig = S.new_page("Dynamic pressure against its reference")
    axes = fig.subplots(max(len(names), 1), 1, sharex=True, sharey=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, names, strict=False):
        color, label = colors[name], S.guidance_label(name)
        ax.set_title(label, loc="left", color=color, fontweight="bold")
        ax.set_ylabel("qbar, kPa")
        traj = trajectories.get(name)
        t = None if traj is None else D.column(traj, "t_s")
        q = None if traj is None else D.column(traj, "qbar_pa", 1e-3)
        if traj is None or t is None or q is None:
            G.no_data(ax, "no trajectory")
            continue
        ax.plot(t, q, color=color, linewidth=1.6, label="qbar flown")
        q_ref = D.column(traj, "qbar_ref_pa", 1e-3)
        if q_ref is not None and np.nanmax(np.abs(q_ref)) > 0.0:
            ax.plot(t, q_ref, color=S.REFERENCE_COLOR, linestyle="--", linewidth=1.1, label="qbar reference")
        limits = [(D.plan_value(plan, name, key), text) for key, text in QBAR_LIMIT_KEYS]
        shown = [f"{text} {value:.0f} Pa" for value, text in limits if value is not None]
        for value, _text in limits:
            if value is not None:
                G.hline(ax, value * 1e-3, "limits: " + ", ".join(shown))
        G.phase_lines(ax, traj, color, S.phase_labels(name, (plan.get(name) or {}).get("phase_names")))
        ax.margins(y=0.1)
        G.axes_legend(ax)
    axes[-1].set_xlabel("time since TAEM start, s")
    return fig.get_figure(root=True)


# ----------------------------------------------------------------------------------------------
# Page 4: altitude and energy against range
# ----------------------------------------------------------------------------------------------


ENERGY_PANELS: tuple[tuple[str, float, str, tuple[str, ...]], ...] = (
    ("h_m", 1e-3, "altitude h, km", ("h_ali_m",)),
    ("energy_height_m", 1e-3, "energy height h + V\u00b2/2g, km", ("energy_height_ali_m", "E_ali_m")),
    ("V_mps", 1.0, "speed V, m/s", ("V_ali_mps",)),
    ("gamma_deg", 1.0, "flight-path angle gamma, deg", ("gamma_ali_deg",)),
)
"""Panels of the energy page: column, scale, axis label, plan keys of the ALI target (in the column's unit)."""


def plot_energy(
    names: list[str],
    trajectories: Mapping[str, pd.DataFrame],
    plan: Mapping[str, Mapping[str, Any]],
    colors: Mapping[str, str],
) -> Figure:
    """Altitude, energy height, speed and flight-path angle against range flown, all guidance.

    An ALI target line is drawn when a plan has the key (``h_ali_m``, ``energy_height_ali_m``,
    ``V_ali_mps``, ``gamma_ali_deg``).
    """
    fig = S.new_page("Altitude and energy against range flown")
    axes = fig.subplots(2, 2, sharex=True).ravel()
    any_target = False
    for ax, (key, scale, ylabel, target_keys) in zip(axes, ENERGY_PANELS, strict=True):
        drawn = False
        for name in names:
            traj = trajectories.get(name)
            s = None if traj is None else D.column(traj, "s_m", 1e-3)
            v = None if traj is None else D.column(traj, key, scale)
            if s is None or v is None:
                continue
            ax.plot(s, v, color=colors[name])
            last = np.flatnonzero(np.isfinite(v))[-1]
            ax.plot(s[last], v[last], marker="o", markersize=5, color=colors[name], markeredgecolor="k",
                    linestyle="none")  # fmt: skip
            drawn = True
        target = next((t for n in names if (t := D.plan_value(plan, n, *target_keys)) is not None), None)
        if target is not None:
            G.hline(ax, target * scale, "ALI target")
            any_target = True
        if not drawn:
            G.no_data(ax)
        ax.set_ylabel(ylabel)
    for ax in axes[2:]:
        ax.set_xlabel("range flown s, km")
    handles: list[Any] = [Line2D([], [], color=colors[n], linewidth=1.6) for n in names]
    labels = [S.guidance_label(n) for n in names]
    handles.append(Line2D([], [], marker="o", markersize=5, color="0.7", markeredgecolor="k", linestyle="none"))
    labels.append("final state")
    if any_target:
        handles.append(Line2D([], [], color=S.LIMIT_COLOR, linestyle="--", linewidth=1.0))
        labels.append("ALI target")
    G.legend_below(fig, handles, labels, ncols=len(labels))
    return fig.get_figure(root=True)


# ----------------------------------------------------------------------------------------------
# Page 5: controls
# ----------------------------------------------------------------------------------------------


CONTROL_PANELS: tuple[tuple[str, str | None, str], ...] = (
    ("alpha_deg", "alpha_cmd_deg", "angle of attack alpha, deg"),
    ("mach", None, "Mach number"),
    ("sigma_deg", "sigma_cmd_deg", "bank angle sigma, deg (+ right)"),
    ("n_g", None, "load factor n, g"),
    ("dsb_deg", "dsb_cmd_deg", "speedbrake deflection, deg"),
    ("L/D", None, "lift-to-drag ratio CL/CD"),
)
"""Panels of the controls page in row order of a 3 x 2 grid: column, command column, axis label."""


def plot_controls(
    names: list[str],
    trajectories: Mapping[str, pd.DataFrame],
    plan: Mapping[str, Mapping[str, Any]],
    colors: Mapping[str, str],
) -> Figure:
    """Controls (actual solid, commanded dashed) against time, with Mach, load factor and L/D.

    Left column: alpha, bank and speedbrake (paper Fig. 7); right column: Mach, load factor (with
    the limit when a plan has ``n_max_g`` or ``load_factor_max_g``) and CL/CD.
    """
    fig = S.new_page("Controls and flight condition against time")
    axes = fig.subplots(3, 2, sharex=True).ravel()
    for ax, (key, cmd_key, ylabel) in zip(axes, CONTROL_PANELS, strict=True):
        drawn = False
        for name in names:
            traj = trajectories.get(name)
            t = None if traj is None else D.column(traj, "t_s")
            if traj is None or t is None:
                continue
            v = D.lift_to_drag(traj) if key == "L/D" else D.column(traj, key)
            if v is None:
                continue
            ax.plot(t, v, color=colors[name], linewidth=1.4)
            cmd = None if cmd_key is None else D.column(traj, cmd_key)
            if cmd is not None:
                ax.plot(t, cmd, color=colors[name], linestyle="--", linewidth=0.9, alpha=0.85)
            G.phase_lines(ax, traj, colors[name], text=False)
            drawn = True
        if key == "n_g":
            n_max = next((x for n in names if (x := D.plan_value(plan, n, *N_MAX_KEYS)) is not None), None)
            if n_max is not None:
                G.hline(ax, n_max, f"limit {n_max:g} g")
                G.axes_legend(ax, "center left")
        if key == "sigma_deg":
            ax.axhline(0.0, color="0.5", linewidth=0.6)
        if not drawn:
            G.no_data(ax)
        ax.set_ylabel(ylabel)
    for ax in axes[-2:]:
        ax.set_xlabel("time since TAEM start, s")
    handles: list[Any] = [Line2D([], [], color=colors[n], linewidth=2) for n in names]
    labels = [S.guidance_label(n) for n in names]
    handles += [
        Line2D([], [], color="0.3"),
        Line2D([], [], color="0.3", linestyle="--", linewidth=0.9),
        Line2D([], [], color="0.3", linestyle=":", linewidth=0.9),
    ]
    labels += ["actual", "commanded", "phase change"]
    G.legend_below(fig, handles, labels, ncols=len(labels))
    return fig.get_figure(root=True)


# ----------------------------------------------------------------------------------------------
# Page 6: corrector cycles
# ----------------------------------------------------------------------------------------------


def _stat_title(what: str, stats: pd.DataFrame, med: str, mx: str, fmt: str, unit: str) -> str:
    """Axes title with the median and maximum of a statistic for every guidance."""
    parts = []
    for name, row in stats.iterrows():
        lead = f"{S.guidance_label(str(name))}: " if len(stats) > 1 else ""
        parts.append(f"{lead}median {format(row[med], fmt)}{unit}, max {format(row[mx], fmt)}{unit}")
    return f"{what} ({'; '.join(parts)})"


def plot_cycles(logs: Mapping[str, pd.DataFrame], stats: pd.DataFrame, colors: Mapping[str, str]) -> Figure:
    """Corrector log per guidance cycle: range error (symlog), iterations, CPU time in ms.

    Parameters
    ----------
    logs : mapping of str to pandas.DataFrame
        Non-empty corrector logs (``t_s, stage, iterations, range_error_m, correction_value, cpu_s``).
    stats : pandas.DataFrame
        From :func:`taemcli.reports.nominal_data.cycle_statistics`.
    colors : mapping
        Colour of each guidance.

    Returns
    -------
    matplotlib.figure.Figure
        The page.
    """
    fig = S.new_page("Predictor-corrector log, one point per guidance cycle")
    ax_err, ax_it, ax_cpu = fig.subplots(3, 1, sharex=True)
    panels = ((ax_err, "range_error_m", 1.0), (ax_it, "iterations", 1.0), (ax_cpu, "cpu_s", 1000.0))
    stages: set[int] = set()
    for name, log in logs.items():
        t = D.column(log, "t_s")
        if t is None:
            continue
        stage = D.column(log, "stage")
        stage_int = np.zeros(t.shape, dtype=int) if stage is None else np.nan_to_num(stage, nan=-1).astype(int)
        for ax, key, scale in panels:
            v = D.column(log, key, scale)
            if v is None:
                continue
            ax.plot(t, v, color=colors[name], linewidth=0.7, alpha=0.5)
            for k in np.unique(stage_int):
                sel = stage_int == k
                ax.plot(t[sel], v[sel], linestyle="none", marker=S.stage_marker(int(k)), markersize=4,
                        color=colors[name], markeredgecolor="k", markeredgewidth=0.3)  # fmt: skip
                stages.add(int(k))
    ax_err.set_yscale("symlog", linthresh=1.0)
    ax_err.axhline(0.0, color="0.5", linewidth=0.6)
    ax_err.set_ylabel("range error, m (symlog)")
    ax_err.set_title(_stat_title("|range error|", stats, "abs_range_error_median_m", "abs_range_error_max_m",
                                 ".1f", " m"), loc="left")  # fmt: skip
    ax_it.set_ylabel("iterations")
    ax_it.yaxis.get_major_locator().set_params(integer=True)
    ax_it.set_title(_stat_title("iterations", stats, "iterations_median", "iterations_max", ".0f", ""), loc="left")
    ax_cpu.set_ylabel("CPU time, ms")
    ax_cpu.set_ylim(bottom=0.0)
    ax_cpu.set_title(_stat_title("CPU time", stats, "cpu_median_ms", "cpu_max_ms", ".2f", " ms"), loc="left")
    ax_cpu.set_xlabel("time since TAEM start, s")
    handles: list[Any] = [Line2D([], [], color=colors[n], linewidth=2) for n in logs]
    labels = [S.guidance_label(n) for n in logs]
    for k in sorted(stages):
        handles.append(Line2D([], [], linestyle="none", marker=S.stage_marker(k), color="0.6", markeredgecolor="k"))
        labels.append(S.stage_label(k))
    # one row holds up to four entries; the stages of a low-energy flight need a second row
    G.legend_below(fig, handles, labels, ncols=min(len(labels), 4))
    return fig.get_figure(root=True)


# ----------------------------------------------------------------------------------------------
# The report
# ----------------------------------------------------------------------------------------------


def nominal_page_builders(
    summary: pd.DataFrame,
    trajectories: Mapping[str, pd.DataFrame],
    cycles: Mapping[str, pd.DataFrame],
    plan: Mapping[str, Mapping[str, Any]],
    provenance: Mapping[str, str],
) -> list[tuple[str, PageBuilder]]:
    """The pages of the nominal report, as (name, builder) pairs; nothing is drawn yet.

    Parameters
    ----------
    summary, trajectories, cycles, plan, provenance
        As for :func:`write_nominal_report`.

    Returns
    -------
    list of (str, callable)
        Page names (``title``, ``ground_track``, ``qbar``, ``energy``, ``controls`` and, when a
        corrector log has rows, ``cycles``) with the functions that draw them.
    """
    names = D.guidance_order(summary, trajectories, cycles, plan)
    colors = S.guidance_colors(names)
    prov = D.normalize_provenance(provenance)
    table = D.summary_table(summary, names)
    success = D.success_flags(summary, names)
    hacs = {n: h for n in names if (h := D.planned_hac(plan.get(n) or {})) is not None}
    ali = D.ali_point(plan, names)
    track_names = [n for n in names if n in trajectories]
    pages: list[tuple[str, PageBuilder]] = [
        ("title", partial(plot_title_page, table, prov, names, colors, success)),
        ("ground_track", partial(plot_ground_track, track_names, trajectories, hacs, colors, ali)),
        ("qbar", partial(plot_qbar, track_names, trajectories, plan, colors)),
        ("energy", partial(plot_energy, track_names, trajectories, plan, colors)),
        ("controls", partial(plot_controls, track_names, trajectories, plan, colors)),
    ]
    logs = D.nonempty_cycles(cycles, names)
    if logs:
        pages.append(("cycles", partial(plot_cycles, logs, D.cycle_statistics(logs), colors)))
    return pages


def write_nominal_report(
    out_dir: Path,
    summary: pd.DataFrame,
    trajectories: dict[str, pd.DataFrame],
    cycles: dict[str, pd.DataFrame],
    plan: dict[str, dict],
    provenance: dict[str, str],
) -> Path:
    """Write the PDF review report of a nominal run to ``out_dir/report.pdf``.

    Parameters
    ----------
    out_dir : pathlib.Path
        Output folder (created if needed).
    summary : pandas.DataFrame
        One row per guidance (a ``guidance`` column, or guidance names as the index) with
        ``success, fail_reason, approach, hac_turn_deg, dx_m, dy_m, dh_m, dV_mps, dgamma_deg,
        dpsi_deg, dE_m, qbar_min_pa, qbar_max_pa, n_max_g, t_final_s``.
    trajectories : dict of str to pandas.DataFrame
        Trajectory of each guidance (columns ``t_s, h_m, x_m, y_m, V_mps, gamma_deg, alpha_deg,
        sigma_deg, dsb_deg, mach, qbar_pa, qbar_ref_pa, n_g, CL, CD, phase, s_m,
        energy_height_m, alpha_cmd_deg, sigma_cmd_deg, dsb_cmd_deg``, ...).
    cycles : dict of str to pandas.DataFrame
        Corrector log of each guidance (``t_s, stage, iterations, range_error_m,
        correction_value, cpu_s``); empty or absent for guidance without a corrector.
    plan : dict of str to dict
        What each guidance planned: the HAC (``hac_center_x_m, hac_center_y_m,
        hac_final_radius_m, hac_spiral_r2_m_per_rad2, turn_dir, hac_turn_deg, x_hac_m, y_ali_m,
        chi_f_rad``), the ALI (``x_ali_m, y_ali_m``) and optionally the limits ``qbar_min_pa``,
        ``qbar_max_pa``, ``n_max_g`` and ALI targets ``h_ali_m``, ``energy_height_ali_m``,
        ``V_ali_mps``, ``gamma_ali_deg``.  Missing keys leave the item out of the plots.
    provenance : dict of str to str
        ``campaign``, ``config_hash``, ``package_version``, ``git_revision``, ``date`` (other
        keys are listed too).

    Returns
    -------
    pathlib.Path
        The path of the report.  The file is written under a temporary name and renamed, so an
        existing report is replaced only by a complete one.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "report.pdf"
    prov = D.normalize_provenance(provenance)
    pages = nominal_page_builders(summary, trajectories, cycles, plan, prov)
    metadata = {
        "Title": f"TAEM nominal report: {prov['campaign']}",
        "Subject": "CPCS and Shuttle TAEM guidance, nominal case",
        "Keywords": f"config {prov['config_hash']}; revision {prov['git_revision']}",
        "Creator": f"taemcli {prov['package_version']}",
    }
    return write_pdf_pages(path, pages, S.footer_text(prov), metadata)
