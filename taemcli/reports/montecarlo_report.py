"""PDF review report of a Monte Carlo folder (``taem montecarlo`` / ``taem report DIR``).

:func:`write_montecarlo_report` reads the stored results (``manifest.json``, ``runs.csv``,
``summary.csv``, ``failure_reasons.csv`` and, when present, ``trajectories.parquet``) and writes
``report.pdf``:

1. the CPCS-against-Shuttle table (paper Table 3) with success rates and Wilson 95 % intervals,
   the dispersion table (paper Table 2) and the most frequent failure reasons;
2. one page per guidance in the manner of the paper's Fig. 8 (CPCS) and Fig. 9 (Shuttle): ground
   tracks, ALI scatter (dx against dy) with the success box, energy height against range to go,
   and the histogram of the terminal energy error;
3. the guidance systems on common axes: ALI scatter and cumulative distributions of |dx|, |dy|;
4. cumulative distributions of every terminal error with the success limits;
5. the dispersed inputs, with the failed cases marked;
6. the failed runs with their reasons and dispersed inputs;
7. the provenance (manifest).

Nothing is computed here beyond sorting and counting what is stored.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from taemcli.reports import style as S
from taemcli.reports.pdf import write_pdf_pages  # noqa: E402

PAPER_TABLE3: dict[str, dict[str, float]] = {
    "cpcs": {"success_rate": 0.992, "mean_abs_dx_m": 50.5136, "mean_abs_dy_m": 15.5080},
    "shuttle": {"mean_abs_dx_m": 889.0017, "mean_abs_dy_m": 12.8810},
}
"""The paper's Monte Carlo figures (Section 6.2 and Table 3)."""

DISP_LABELS: dict[str, str] = {
    "disp_lon_deg": "d lon, deg",
    "disp_lat_deg": "d lat, deg",
    "disp_speed_mps": "d V, m/s",
    "disp_gamma_deg": "d gamma, deg",
    "disp_psi_deg": "d psi, deg",
    "disp_cl_factor": "C_L factor",
    "disp_cd_factor": "C_D factor",
    "disp_mass_factor": "mass factor",
    "disp_density_factor": "density factor",
}
ERROR_LABELS: dict[str, tuple[str, str]] = {
    "dx_m": ("|dx|", "m"),
    "dy_m": ("|dy|", "m"),
    "dV_mps": ("|dV|", "m/s"),
    "dgamma_deg": ("|dgamma|", "deg"),
    "dpsi_deg": ("|dpsi|", "deg"),
    "dE_m": ("|dE|", "m"),
}
LIMIT_KEYS: dict[str, str] = {
    "dx_m": "dx_max_m",
    "dy_m": "dy_max_m",
    "dV_mps": "dV_max_mps",
    "dgamma_deg": "dgamma_max_deg",
    "dpsi_deg": "dpsi_max_deg",
}
FAIL_COLOR = "0.2"
"""Colour of failed runs in line plots and histograms (neutral against every guidance colour)."""


class MonteCarloData:
    """The stored results of one Monte Carlo folder, as read by the report."""

    def __init__(self, out_dir: Path) -> None:
        self.dir = Path(out_dir)
        self.manifest: dict[str, Any] = json.loads((self.dir / "manifest.json").read_text(encoding="utf-8"))
        text = {"guidance": str, "fail_reason": str, "approach": str}
        self.runs = pd.read_csv(self.dir / "runs.csv", dtype=text)
        for col in text:
            self.runs[col] = self.runs[col].fillna("")
        self.runs["success"] = self.runs["success"].astype(str).str.lower().isin(["true", "1"])
        self.summary = pd.read_csv(self.dir / "summary.csv")
        reasons = self.dir / "failure_reasons.csv"
        self.reasons = (
            pd.read_csv(reasons) if reasons.exists() else pd.DataFrame(columns=["guidance", "reason", "count"])
        )
        traj = self.dir / "trajectories.parquet"
        cols = ["case_id", "guidance", "x_m", "y_m", "s_m", "energy_height_m"]
        self.trajectories = pd.read_parquet(traj, columns=cols) if traj.exists() else None
        present = list(dict.fromkeys(self.runs["guidance"]))
        self.guidances = [g for g in self.manifest.get("guidances", present) if g in present] or present
        self.colors = S.guidance_colors(self.guidances)
        self.criteria: dict[str, float] = self.manifest.get("success_criteria", {})

    def of(self, g: str) -> pd.DataFrame:
        """The rows of one guidance."""
        return self.runs[self.runs["guidance"] == g]

    def srow(self, g: str) -> pd.Series | None:
        """The summary row of one guidance."""
        sub = self.summary[self.summary["guidance"] == g]
        return sub.iloc[0] if len(sub) else None


def _fmt(v: Any, digits: int = 1) -> str:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    return "-" if not math.isfinite(x) else f"{x:.{digits}f}"


def _table(ax: Any, cells: list[list[str]], cols: list[str], rows: list[str] | None = None, **kw: Any) -> Any:
    ax.axis("off")
    tab = ax.table(cellText=cells, colLabels=cols, rowLabels=rows, loc="upper center", cellLoc="center", **kw)
    tab.auto_set_font_size(False)
    tab.set_fontsize(kw.pop("fontsize", 8) if "fontsize" in kw else 8)
    for (r, _), cell in tab.get_celld().items():
        if r == 0:
            cell.set_text_props(fontweight="bold")
            cell.set_facecolor("0.92")
    return tab


# -- page 1 --------------------------------------------------------------------------------------


def page_title(d: MonteCarloData) -> Figure:
    """Table 3 with success rates, Table 2 and the failure reasons."""
    m = d.manifest
    done, total = int(len(d.runs)), int(m.get("runs", 0)) * max(len(m.get("guidances", [])), 1)
    page = S.new_page("Monte Carlo: CPCS against Shuttle TAEM guidance on the same dispersed cases", constrained=False)
    state = "complete" if done >= total else f"INCOMPLETE: {done} of {total} flights"
    page.text(
        0.5,
        0.925,
        f"campaign {m.get('campaign')!r}, {m.get('runs')} cases, root seed {m.get('root_seed')}, "
        f"guidance {', '.join(S.guidance_label(g) for g in d.guidances)}; {state}",
        ha="center",
        fontsize=9,
    )
    if m.get("fault_injection"):
        page.text(0.5, 0.895, f"FAULT INJECTION ACTIVE (test run): {m['fault_injection']}", ha="center", color="red")
    grid = page.add_gridspec(
        2, 2, height_ratios=(1.25, 1.0), top=0.84, bottom=0.02, left=0.02, right=0.98, wspace=0.06, hspace=0.12
    )
    ax = page.add_subplot(grid[0, 0])
    metrics = [
        ("runs", "runs", 0),
        ("successes", "successes", 0),
        ("success rate, %", "success_rate", 1),
        ("  Wilson 95 % interval, %", "success_rate_ci", 1),
        ("mean |dx|, m (all runs)", "mean_abs_dx_m", 1),
        ("mean |dy|, m (all runs)", "mean_abs_dy_m", 1),
        ("95 % |dx|, m", "p95_abs_dx_m", 1),
        ("95 % |dy|, m", "p95_abs_dy_m", 1),
        ("mean |dx|, m (successes)", "success_mean_abs_dx_m", 1),
        ("mean |dy|, m (successes)", "success_mean_abs_dy_m", 1),
        ("mean |dV|, m/s", "all_mean_abs_dV_mps", 2),
        ("mean |dgamma|, deg", "all_mean_abs_dgamma_deg", 2),
        ("mean dE, m", "all_mean_dE_m", 1),
        ("std dE, m", "all_std_dE_m", 1),
        ("mean CPU per flight, s", "cpu_s_mean", 3),
        ("low-energy stage used, cases", "low_energy_cases", 0),
    ]
    # "paper Shuttle" rather than the full label: the four value columns share two thirds of the width
    cols = [S.guidance_label(g) for g in d.guidances] + [
        f"paper {S.guidance_label(g).split()[0]}" for g in ("cpcs", "shuttle")
    ]
    cells = []
    for label, key, digits in metrics:
        row = [label]
        for g in d.guidances:
            s = d.srow(g)
            v = s[key] if s is not None and key in s else math.nan
            if key == "success_rate_ci" and s is not None:
                row.append(f"{100 * s['success_rate_lo']:.1f}-{100 * s['success_rate_hi']:.1f}")
            elif key == "success_rate" and s is not None:
                row.append(f"{100 * v:.1f}")
            else:
                row.append(_fmt(v, digits))
        for g in ("cpcs", "shuttle"):
            pv = PAPER_TABLE3.get(g, {}).get(key)
            row.append("-" if pv is None else (f"{100 * pv:.1f}" if key == "success_rate" else f"{pv:.1f}"))
        cells.append(row)
    widths = [0.34] + [0.66 / len(cols)] * len(cols)
    tab = _table(ax, cells, ["", *cols], colWidths=widths)
    tab.scale(1.0, 1.17)
    for (r, c), cell in tab.get_celld().items():
        if c == 0 and r > 0:
            cell.set_text_props(ha="left")
            cell.PAD = 0.03
    ax.set_title("Position error at the ALI (paper Table 3); success rate with Wilson 95 % interval", fontsize=9)

    ax = page.add_subplot(grid[0, 1])
    spec = m.get("dispersions", {}).get("variables", {})
    dcells = []
    for name in m.get("draw_order", list(spec)):
        v = spec.get(name)
        if not v:
            continue
        mode = v.get("mode") or ("relative" if name in ("cl", "cd", "mass", "density") else "absolute")
        if v.get("distribution") == "uniform":
            par = f"[{v.get('low'):g}, {v.get('high'):g}]"
        elif v.get("distribution") == "truncated_gaussian":
            par = f"3s {v.get('three_sigma'):g} in [{v.get('low'):g}, {v.get('high'):g}]"
        else:
            par = f"3s {v.get('three_sigma'):g}"
        if mode == "relative":
            par += " (fraction)"
        dcells.append([name, v.get("distribution", ""), mode, par])
    dcells.append(["runs", "", "", str(m.get("runs"))])
    _table(ax, dcells, ["variable", "distribution", "mode", "parameters"]).scale(1.0, 1.25)
    ax.set_title("Dispersions (paper Table 2)", fontsize=9)

    ax = page.add_subplot(grid[1, :])
    rcells = []
    for g in d.guidances:
        sub = d.reasons[d.reasons["guidance"] == g].head(6)
        for _, r in sub.iterrows():
            rcells.append([S.guidance_label(g), str(r["reason"])[:110], str(int(r["count"]))])
    if rcells:
        tab = _table(
            ax, rcells, ["guidance", "failure reason (a run may have several)", "runs"], colWidths=[0.12, 0.7, 0.08]
        )
        tab.scale(1.0, 1.15)
    else:
        ax.axis("off")
        ax.text(0.5, 0.8, "no failed runs", ha="center", fontsize=11)
    ax.set_title("Most frequent failure reasons", fontsize=9)
    return page.figure


# -- pages per guidance (paper Fig. 8 and 9) ------------------------------------------------------


def _scatter_limits(values: np.ndarray, box: float) -> float:
    """Half-width of the axes: the box with a margin, or the 98th percentile of |values| if larger."""
    v = np.abs(values[np.isfinite(values)])
    if v.size == 0:
        return max(1.3 * box, 1.0)
    return float(max(1.3 * box, 1.2 * np.percentile(v, 98.0), 1.0))


def _ali_scatter(ax: Any, d: MonteCarloData, guidances: list[str], alpha: float = 0.7, zoom: bool = False) -> None:
    """dx against dy; the axes cover the success box (``zoom``: only the bulk of the points)."""
    bx, by = float(d.criteria.get("dx_max_m", 500.0)), float(d.criteria.get("dy_max_m", 100.0))
    lim_x = lim_y = 0.0
    outside = 0
    for g in guidances:
        sub = d.of(g)
        ok = sub["success"].to_numpy()
        dx, dy = sub["dx_m"].to_numpy(float), sub["dy_m"].to_numpy(float)
        lim_x = max(lim_x, _scatter_limits(dx, 0.0 if zoom else bx))
        lim_y = max(lim_y, _scatter_limits(dy, 0.0 if zoom else by))
        c = d.colors[g]
        ax.scatter(dx[ok], dy[ok], s=7, color=c, alpha=alpha, lw=0, label=f"{S.guidance_label(g)} success ({ok.sum()})")
        ax.scatter(
            dx[~ok], dy[~ok], s=16, color=c, marker="x", lw=0.9, label=f"{S.guidance_label(g)} failed ({(~ok).sum()})"
        )
    for g in guidances:
        sub = d.of(g)
        dx, dy = sub["dx_m"].to_numpy(float), sub["dy_m"].to_numpy(float)
        outside += int(((np.abs(dx) > lim_x) | (np.abs(dy) > lim_y)).sum())
    ax.add_patch(plt.Rectangle((-bx, -by), 2 * bx, 2 * by, fill=False, ls="--", color=S.LIMIT_COLOR, lw=1.0))
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0, color="0.6", lw=0.6)
    ax.set_xlim(-lim_x, lim_x)
    ax.set_ylim(-lim_y, lim_y)
    ax.set_xlabel("downrange error dx at the ALI, m")
    ax.set_ylabel("crossrange error dy, m")
    ax.set_title(f"ALI dispersion (dashed: success box |dx| <= {bx:g} m, |dy| <= {by:g} m)")
    if outside:
        ax.text(0.01, 0.01, f"{outside} points outside the axes", transform=ax.transAxes, fontsize=7, color="0.3")
    ax.legend(loc="upper right", fontsize=7)


def _trajectory_groups(d: MonteCarloData, g: str) -> list[tuple[pd.DataFrame, bool]]:
    if d.trajectories is None:
        return []
    ok = dict(zip(d.of(g)["case_id"], d.of(g)["success"], strict=True))
    sub = d.trajectories[d.trajectories["guidance"] == g]
    return [(t, bool(ok.get(cid, False))) for cid, t in sub.groupby("case_id", sort=True)]


def _lines(ax: Any, groups: list[tuple[np.ndarray, np.ndarray, bool]], color: str) -> None:
    good = [np.column_stack([x, y]) for x, y, ok in groups if ok]
    bad = [np.column_stack([x, y]) for x, y, ok in groups if not ok]
    alpha = float(min(0.6, max(0.08, 12.0 / max(len(good), 1))))
    if good:
        ax.add_collection(LineCollection(good, colors=color, linewidths=0.6, alpha=alpha))
    if bad:
        ax.add_collection(
            LineCollection(bad, colors=FAIL_COLOR, linewidths=0.6, alpha=float(min(0.7, max(0.15, 20.0 / len(bad)))))
        )
    ax.autoscale_view()


def _no_data(ax: Any, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")


def page_guidance(d: MonteCarloData, g: str, fig_no: str) -> Figure:
    """Ground tracks, ALI scatter, energy against range to go and dE histogram of one guidance."""
    label = S.guidance_label(g)
    page = S.new_page(f"Monte Carlo simulations using {label} (in the manner of the paper's Fig. {fig_no})")
    axs = page.subplots(2, 2)
    color = d.colors[g]
    groups = _trajectory_groups(d, g)
    target = d.manifest.get("ali_target", {})
    ax = axs[0, 0]
    if groups:
        _lines(ax, [(t["y_m"].to_numpy() / 1e3, t["x_m"].to_numpy() / 1e3, ok) for t, ok in groups], color)
        if "x_m" in target:
            ax.plot(target["y_m"] / 1e3, target["x_m"] / 1e3, "k*", ms=9, label="ALI")
        ax.plot([0, 0], [0, 3.0], color=S.RUNWAY_COLOR, lw=3, label="runway")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(loc="lower right", fontsize=7)
    else:
        _no_data(ax, "no trajectories stored")
    ax.set_xlabel("crossrange y, km (runway frame, + right)")
    ax.set_ylabel("downrange x, km")
    ax.set_title("(a) ground tracks (dark grey: failed runs)")

    _ali_scatter(axs[0, 1], d, [g], zoom=True)
    axs[0, 1].set_title("(b) " + axs[0, 1].get_title())

    ax = axs[1, 0]
    if groups:
        series = []
        for t, ok in groups:
            s = t["s_m"].to_numpy()
            series.append(((s[-1] - s) / 1e3, t["energy_height_m"].to_numpy() / 1e3, ok))
        _lines(ax, series, color)
        if "energy_height_m" in target:
            ax.plot(0.0, target["energy_height_m"] / 1e3, "k*", ms=10, label="ALI target")
            ax.legend(loc="upper left", fontsize=7)
        ax.invert_xaxis()
    else:
        _no_data(ax, "no trajectories stored")
    ax.set_xlabel("range to go along the flown path, km")
    ax.set_ylabel("energy height h + V^2/2g, km")
    ax.set_title("(c) energy height against range to go")

    ax = axs[1, 1]
    sub = d.of(g)
    de = sub["dE_m"].to_numpy(float)
    ok_runs = sub["success"].to_numpy(bool)
    fin = np.isfinite(de)
    if fin.any():
        lo, hi = np.percentile(de[fin], [0.5, 99.5])
        span = max(hi - lo, 1.0)
        bins = np.linspace(lo - 0.05 * span, hi + 0.05 * span, 41)
        ax.hist(np.clip(de[fin & ok_runs], bins[0], bins[-1]), bins=bins, color=color, alpha=0.8, label="success")
        ax.hist(np.clip(de[fin & ~ok_runs], bins[0], bins[-1]), bins=bins, color=FAIL_COLOR, alpha=0.7, label="failed")
        ax.axvline(0.0, color="k", lw=0.8)
        ax.legend(fontsize=7)
        srow = d.srow(g)
        stats = (
            ""
            if srow is None
            else f": mean {_fmt(srow.get('all_mean_dE_m'))} m, std {_fmt(srow.get('all_std_dE_m'))} m"
        )
        ax.set_title(f"(d) terminal energy error{stats}")
    else:
        _no_data(ax, "no terminal energy values")
        ax.set_title("(d) terminal energy error")
    ax.set_xlabel("dE = E_final - E_ALI, m (energy height)")
    ax.set_ylabel("runs")
    return page.figure


# -- comparison pages -------------------------------------------------------------------------------


def _cdf(ax: Any, d: MonteCarloData, metric: str, log: bool) -> None:
    name, unit = ERROR_LABELS[metric]
    for g in d.guidances:
        v = np.sort(np.abs(d.of(g)[metric].to_numpy(float)))
        v = v[np.isfinite(v)]
        if v.size == 0:
            continue
        y = np.arange(1, v.size + 1) / v.size
        ax.step(np.maximum(v, 1e-3) if log else v, 100 * y, where="post", color=d.colors[g], label=S.guidance_label(g))
    lim = d.criteria.get(LIMIT_KEYS.get(metric, ""), None)
    if lim:
        ax.axvline(float(lim), color=S.LIMIT_COLOR, ls="--", lw=1.0, label=f"limit {float(lim):g} {unit}")
    if log:
        ax.set_xscale("log")
    ax.set_xlabel(f"{name}, {unit}")
    ax.set_ylabel("runs at or below, %")
    ax.set_ylim(0, 101)
    ax.legend(fontsize=7, loc="lower right")


def page_comparison(d: MonteCarloData) -> Figure:
    """Both guidance systems on common axes."""
    page = S.new_page("Terminal position errors, every guidance on the same cases")
    axs = page.subplots(1, 3, width_ratios=(1.4, 1.0, 1.0))
    _ali_scatter(axs[0], d, d.guidances, alpha=0.5)
    _cdf(axs[1], d, "dx_m", log=True)
    axs[1].set_title("cumulative distribution of |dx|")
    _cdf(axs[2], d, "dy_m", log=True)
    axs[2].set_title("cumulative distribution of |dy|")
    return page.figure


def page_cdfs(d: MonteCarloData) -> Figure:
    """Cumulative distributions of every terminal error."""
    page = S.new_page("Terminal errors at the ALI: cumulative distributions (dashed: success limits)")
    axs = page.subplots(2, 3)
    for ax, metric in zip(axs.flat, ERROR_LABELS, strict=True):
        _cdf(ax, d, metric, log=True)
        ax.set_title(ERROR_LABELS[metric][0])
    return page.figure


def page_inputs(d: MonteCarloData) -> Figure:
    """Histograms of the dispersed inputs with the failed cases of each guidance marked."""
    page = S.new_page(
        "Dispersed inputs as applied to the truth model (read back from the built cases); ticks: failed runs"
    )
    axs = page.subplots(3, 3)
    first = d.of(d.guidances[0]) if d.guidances else d.runs
    for ax, (col, label) in zip(axs.flat, DISP_LABELS.items(), strict=True):
        v = first[col].to_numpy(float) if col in first else np.array([])
        v = v[np.isfinite(v)]
        if v.size == 0 or np.allclose(v, v[0]):
            _no_data(ax, "not dispersed")
            ax.set_title(label)
            continue
        bins = np.linspace(v.min(), v.max(), int(np.clip(np.sqrt(v.size), 8, 40)) + 1)
        ax.hist(v, bins=bins, color="0.8", label=f"all cases ({v.size})")
        ax.set_ylim(0, ax.get_ylim()[1] * (1.0 + 0.12 * len(d.guidances)))
        rug = ax.get_xaxis_transform()  # x in data, y in axes fraction
        for i, g in enumerate(d.guidances):
            sub = d.of(g)
            fv = sub.loc[~sub["success"], col].to_numpy(float)
            fv = fv[np.isfinite(fv)]
            label_g = f"{S.guidance_label(g)} failed ({fv.size})"
            y = np.full(fv.size, 0.95 - 0.09 * i)
            ax.plot(fv, y, "|", ms=9, mew=1.3, color=d.colors[g], transform=rug, label=label_g)
        ax.set_title(label)
        ax.legend(fontsize=6, loc="center right")
    return page.figure


def page_failures(d: MonteCarloData, limit: int = 28) -> Figure:
    """The failed runs with their reasons and inputs (first ``limit``)."""
    page = S.new_page("Failed runs: reasons and dispersed inputs")
    ax = page.subplots(1, 1)
    failed = d.runs[~d.runs["success"]]
    if failed.empty:
        ax.axis("off")
        ax.text(0.5, 0.7, "no failed runs", ha="center", fontsize=12)
        return page.figure
    cols = list(DISP_LABELS)
    cells = []
    per = max(limit // max(len(d.guidances), 1), 1)
    shown = pd.concat([failed[failed["guidance"] == g].head(per) for g in d.guidances]) if d.guidances else failed
    shown = shown.head(limit)
    for _, r in shown.iterrows():
        reason = str(r["fail_reason"])
        cells.append(
            [
                str(int(r["case_id"])),
                S.guidance_label(str(r["guidance"])),
                reason[:70] + ("..." if len(reason) > 70 else ""),
            ]
            + [_fmt(r[c], 3 if "factor" in c else 2) for c in cols]
        )
    heads = ["case", "guidance", "reason"] + [DISP_LABELS[c].replace(", ", "\n") for c in cols]
    widths = [0.04, 0.07, 0.35] + [0.06] * len(cols)
    tab = _table(ax, cells, heads, colWidths=widths)
    tab.set_fontsize(6.5)
    tab.scale(1.0, 1.2)
    for (row, col), cell in tab.get_celld().items():
        if col == 2 and row > 0:
            cell.set_text_props(ha="left")
            cell._loc = "left"
    counts = ", ".join(f"{S.guidance_label(g)} {int((failed['guidance'] == g).sum())}" for g in d.guidances)
    note = f"; the first {len(shown)} shown, by guidance (all in runs.csv)" if len(shown) < len(failed) else ""
    ax.set_title(f"{len(failed)} failed flights ({counts}){note}")
    return page.figure


def page_provenance(d: MonteCarloData) -> Figure:
    """The manifest, as text."""
    page = S.new_page("Provenance")
    m = d.manifest
    keys = [
        "campaign", "campaign_file", "config_hash", "study_hash", "package_version", "git_revision", "created_utc",
        "python", "root_seed", "runs", "guidances", "seeding", "draw_order", "case_timeout_s", "trajectory_sample_s",
        "status", "flights_done", "flights_total", "fault_injection",
    ]  # fmt: skip
    lines = [f"{k}: {m[k]}" for k in keys if k in m]
    for i, s in enumerate(m.get("sessions", []), start=1):
        lines.append(
            f"session {i}: {s.get('started_utc')} -> {s.get('finished_utc')}, {s.get('status')}, flew "
            f"{s.get('flights_flown')} flights in {s.get('wall_s')} s on {s.get('executor', '-')}"
        )
    lines.append(f"success criteria: {m.get('success_criteria')}")
    lines.append(f"constraints: {m.get('constraints')}")
    text = "\n".join(_wrap(line, 150) for line in lines)
    page.text(0.02, 0.93, text, va="top", ha="left", family="monospace", fontsize=7.5)
    return page.figure


def _wrap(line: str, width: int) -> str:
    return "\n    ".join(line[i : i + width] for i in range(0, len(line), width)) if len(line) > width else line


def page_builders(d: MonteCarloData) -> list[tuple[str, Callable[[], Figure]]]:
    """The report's pages, in order."""
    pages: list[tuple[str, Callable[[], Figure]]] = [("summary", lambda: page_title(d))]
    fig_no = {"cpcs": "8", "shuttle": "9"}
    for g in d.guidances:
        pages.append((f"guidance-{g}", functools.partial(page_guidance, d, g, fig_no.get(g, "8/9"))))
    pages += [
        ("comparison", lambda: page_comparison(d)),
        ("cdfs", lambda: page_cdfs(d)),
        ("inputs", lambda: page_inputs(d)),
        ("failures", lambda: page_failures(d)),
        ("provenance", lambda: page_provenance(d)),
    ]
    return pages


def _footer(m: dict[str, Any]) -> str:
    return (
        f"taemcli Monte Carlo report  |  campaign {m.get('campaign')}  |  config {str(m.get('config_hash'))[:16]}  |  "
        f"seed {m.get('root_seed')}  |  rev {m.get('git_revision')}"
    )


def write_montecarlo_report(out_dir: Path, png_dir: Path | None = None) -> Path:
    """Write ``out_dir/report.pdf`` from the stored Monte Carlo results.

    Parameters
    ----------
    out_dir : Path
        A Monte Carlo folder with ``manifest.json``, ``runs.csv`` and ``summary.csv``.
    png_dir : Path, optional
        Also save every page as a PNG there (for review).

    Returns
    -------
    Path
        The report (written under a temporary name, then renamed).
    """
    d = MonteCarloData(out_dir)
    path = d.dir / "report.pdf"
    pages = page_builders(d)
    meta = {
        "Title": f"TAEM Monte Carlo report: {d.manifest.get('campaign')}",
        "Subject": "CPCS and Shuttle TAEM guidance, Monte Carlo",
        "Creator": f"taemcli {d.manifest.get('package_version')}",
    }
    return write_pdf_pages(path, pages, _footer(d.manifest), meta, png_dir)


__all__ = ["MonteCarloData", "write_montecarlo_report"]
