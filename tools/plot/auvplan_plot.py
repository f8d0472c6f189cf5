#!/usr/bin/env python3
"""Draws an auvplan run: `auvplan plot` calls this with the JSON of
`auvplan export SCENARIO --json-map` (scenario, per-cell arrays, run).

    auvplan_plot.py MAP.json -o OUT.png|OUT.svg [--size WxH] [--dpi N] [--title T]

2D: obstacles (grey), r_max danger band (orange), cells blocked by later
events (red) or freed by them (green outline), the current as arrows, the
initial path dashed, replans and the executed path solid, start and goal,
metrics in the caption. 3D: a voxel perspective view plus xy, xz and yz
projections (obstacle shading = fraction of the column that is blocked).
With a bathymetry obstacle file the seabed depth is shaded under the map
(2D, and the 3D xy projection) with a colour bar.
Axes: x to the right, y up (cell centres at integer coordinates). The
figure is exactly W x H pixels (PNG) or W/dpi x H/dpi inches (SVG, in pt).
"""
import argparse
import json
import os
import sys

# Exit codes (tools/cli/cmd_plot.cpp reads them): 0 drawn, 1 could not read
# the input or write the output (one line on stderr says why), 2 bad command
# line, 4 matplotlib or numpy missing.
EXIT_NO_MODULES = 4
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
except ImportError as e:
    print(f"auvplan_plot.py: {e} (Debian: apt-get install python3-matplotlib python3-numpy)",
          file=sys.stderr)
    sys.exit(EXIT_NO_MODULES)

INITIAL = "#1f77b4"
REPLAN = "#ff7f0e"
EXECUTED = "#111111"
OBSTACLE = "#555555"
DANGER = "#fdd9a0"
EVENT_ADD = "#d62728"
EVENT_CLEAR = "#2ca02c"


def load(path):
    with open(path, encoding="utf-8") as f:
        d = json.load(f)
    size = d["size"] + ([1] if d["dim"] == 2 else [])
    w, h, depth = size
    shape = (depth, h, w)  # index x + W (y + H z)
    if "event_not_reached" not in d:  # `export --json-map` has every event in "event"
        d["event_not_reached"] = [0] * len(d["occupied"])
        d["events_not_reached"] = []
    for key in ("occupied", "event", "event_not_reached", "distance", "u", "v", "w"):
        d[key] = np.asarray(d[key], dtype=float).reshape(shape)
    d["W"], d["H"], d["D"] = w, h, depth
    if d.get("seabed") is not None:  # per column, null = no data
        d["seabed"] = np.array([np.nan if v is None else v for v in d["seabed"]],
                               dtype=float).reshape((h, w))
    else:
        d["seabed"] = None
    return d


def draw_seabed(ax, d, fig=None):
    """Seabed depth (m, positive down) shaded under the map; land (depth <= 0)
    is left to the obstacle layer."""
    sb = d["seabed"]
    if sb is None:
        return
    W, H = d["W"], d["H"]
    water = np.where(sb > 0, sb, np.nan)
    if not np.isfinite(water).any():
        return
    im = ax.imshow(water, origin="lower", extent=(-0.5, W - 0.5, -0.5, H - 0.5), cmap="Blues",
                   interpolation="nearest", zorder=0.5)
    if fig is not None:  # the 2D layout: a bar between the map and the legend
        cb = fig.colorbar(im, cax=fig.add_axes([0.745, 0.12, 0.015, 0.80]))
        cb.set_label("seabed depth (m)", fontsize=8)
        cb.ax.invert_yaxis()  # deeper down


def paths(run):
    """(label, cells, style) for every path of the run, in drawing order:
    the executed path first, wide and translucent, then the initial path and
    the replans on top of it (the vehicle follows each replan, so they
    overlap the executed path; 3D axes draw in call order)."""
    out = []
    if run.get("executed", {}).get("path"):
        out.append(("executed", np.asarray(run["executed"]["path"], float), "executed"))
    if run.get("initial", {}).get("path"):
        out.append(("initial", np.asarray(run["initial"]["path"], float), "initial"))
    for i, rp in enumerate(run.get("replans", [])):
        if rp.get("path"):
            out.append((f"replan {i + 1} (after {rp['after_moves']} moves)",
                        np.asarray(rp["path"], float), "replan"))
    return out


STYLE = {
    "executed": dict(color=EXECUTED, linestyle="-", linewidth=4.5, alpha=0.35, zorder=5),
    "initial": dict(color=INITIAL, linestyle="--", linewidth=1.6, zorder=6),
    "replan": dict(color=REPLAN, linestyle="-", linewidth=1.6, zorder=7),
}


def caption(d):
    run = d["run"]
    p = d["params"]
    parts = [f"status {run.get('status')}",
             f"c={p['c']:g} r_min={p['r_min']:g} r_max={p['r_max']:g} "
             f"k={p['k']:g} ({p['mode']}) a={p['a']:g} model={p['model']}"]
    m = (run.get("executed") or {}).get("metrics")
    if m:
        def f(x):
            return "inf" if x is None else f"{x:.2f}"
        parts.append("executed: " + "  ".join(
            f"{k}={f(m[k])}" for k in ("L", "num", "turn", "S1", "S2", "energy")))
    if run.get("replans"):
        parts.append(f"{len(run['replans'])} replan(s)")
    return "   |   ".join(parts)


def draw_layers_2d(ax, d):
    occ = d["occupied"][0]
    ev = d["event"][0]
    dist = d["distance"][0]
    r_max = d["params"]["r_max"]
    W, H = d["W"], d["H"]
    ext = (-0.5, W - 0.5, -0.5, H - 0.5)
    draw_seabed(ax, d, ax.figure)
    if r_max > 0:
        band = (dist <= r_max + 1e-6) & (occ == 0)
        ax.imshow(np.where(band, 1.0, np.nan), origin="lower", extent=ext,
                  cmap=ListedColormap([DANGER]), vmin=0, vmax=1, interpolation="nearest",
                  zorder=1)
    ax.imshow(np.where(occ > 0, 1.0, np.nan), origin="lower", extent=ext,
              cmap=ListedColormap([OBSTACLE]), vmin=0, vmax=1, interpolation="nearest", zorder=2)
    if (ev == 1).any():
        ax.imshow(np.where(ev == 1, 1.0, np.nan), origin="lower", extent=ext,
                  cmap=ListedColormap([EVENT_ADD]), vmin=0, vmax=1, interpolation="nearest",
                  zorder=3)
    if (ev == 2).any():
        ys, xs = np.nonzero(ev == 2)
        ax.scatter(xs, ys, marker="s", s=30, facecolors="none", edgecolors=EVENT_CLEAR,
                   linewidths=1.0, zorder=3)
    nr = d["event_not_reached"][0]
    if (nr > 0).any():
        ys, xs = np.nonzero(nr > 0)
        ax.scatter(xs, ys, marker="x", s=14, color=EVENT_ADD, alpha=0.45, linewidths=0.8,
                   zorder=3)
    if d["has_current"]:
        step = max(1, int(np.ceil(max(W, H) / 25)))
        ys, xs = np.mgrid[0:H:step, 0:W:step]
        u = d["u"][0][::step, ::step]
        v = d["v"][0][::step, ::step]
        if np.hypot(u, v).max() > 0:
            ax.quiver(xs, ys, u, v, color="#4a7bb7", alpha=0.7, width=0.0025, zorder=4)
    ax.set_xlim(-0.5, W - 0.5)
    ax.set_ylim(-0.5, H - 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")


def legend_handles(d):
    h = [Patch(color=OBSTACLE, label="obstacle")]
    if d["params"]["r_max"] > 0:
        h.append(Patch(color=DANGER, label=f"d <= r_max = {d['params']['r_max']:g}"))
    if (d["event"] == 1).any():
        h.append(Patch(color=EVENT_ADD, label="appears (event)"))
    if (d["event"] == 2).any():
        h.append(Patch(facecolor="none", edgecolor=EVENT_CLEAR, label="cleared (event)"))
    if (d["event_not_reached"] > 0).any():
        when = ", ".join(str(e["after_moves"]) for e in d["events_not_reached"])
        h.append(Line2D([], [], marker="x", color=EVENT_ADD, alpha=0.45, linestyle="none",
                        label=f"event not reached\n(after {when} moves)"))
    h.append(Line2D([], [], **STYLE["initial"], label="initial path"))
    if d["run"].get("replans"):
        h.append(Line2D([], [], **STYLE["replan"], label="replanned path"))
    h.append(Line2D([], [], **STYLE["executed"], label="executed path"))
    h.append(Line2D([], [], marker="o", color="#2ca02c", linestyle="none", label="start"))
    h.append(Line2D([], [], marker="*", color="#d62728", markersize=12, linestyle="none",
                    label="goal"))
    return h


def plot_2d(fig, d):
    ax = fig.add_axes([0.07, 0.12, 0.66, 0.80])
    draw_layers_2d(ax, d)
    for _, p, kind in paths(d["run"]):
        ax.plot(p[:, 0], p[:, 1], **STYLE[kind])
    ax.plot(*d["start"], marker="o", color="#2ca02c", markersize=9, zorder=8)
    ax.plot(*d["goal"], marker="*", color="#d62728", markersize=15, zorder=8)
    right = 0.80 if d["seabed"] is not None else 0.75
    fig.legend(handles=legend_handles(d), loc="center left", bbox_to_anchor=(right, 0.55),
               fontsize=9, frameon=False)


def projection(ax, d, axes, label):
    """Max-projection of the obstacles onto the plane of `axes` (0 x, 1 y, 2 z)."""
    occ = d["occupied"]  # (z, y, x)
    ev = d["event"]
    numpy_axis = {0: 2, 1: 1, 2: 0}
    drop = ({0, 1, 2} - set(axes)).pop()
    frac = occ.mean(axis=numpy_axis[drop])
    evp = (ev == 1).any(axis=numpy_axis[drop])
    # frac is indexed by the remaining numpy axes in (z, y, x) order: put
    # the first plotted axis along columns.
    order = sorted(axes, key=lambda a: numpy_axis[a])  # numpy order of the two kept axes
    if order[0] != axes[1]:
        frac, evp = frac.T, evp.T
    n0 = [d["W"], d["H"], d["D"]][axes[0]]
    n1 = [d["W"], d["H"], d["D"]][axes[1]]
    ext = (-0.5, n0 - 0.5, -0.5, n1 - 0.5)
    if axes == (0, 1):
        draw_seabed(ax, d)
    ax.imshow(np.where(frac > 0, frac, np.nan), origin="lower", extent=ext, cmap="Greys",
              vmin=0, vmax=1.2, interpolation="nearest", alpha=0.6 if d["seabed"] is not None
              and axes == (0, 1) else 1.0)
    if evp.any():
        ax.imshow(np.where(evp, 1.0, np.nan), origin="lower", extent=ext,
                  cmap=ListedColormap([EVENT_ADD]), alpha=0.5, interpolation="nearest")
    nrp = (d["event_not_reached"] > 0).any(axis=numpy_axis[drop])
    if order[0] != axes[1]:
        nrp = nrp.T
    if nrp.any():
        c1, c0 = np.nonzero(nrp)
        ax.scatter(c0, c1, marker="x", s=10, color=EVENT_ADD, alpha=0.45, linewidths=0.7)
    for _, p, kind in paths(d["run"]):
        ax.plot(p[:, axes[0]], p[:, axes[1]], **STYLE[kind])
    ax.plot(d["start"][axes[0]], d["start"][axes[1]], "o", color="#2ca02c", zorder=8)
    ax.plot(d["goal"][axes[0]], d["goal"][axes[1]], "*", color="#d62728", markersize=12,
            zorder=8)
    ax.set_xlim(-0.5, n0 - 0.5)
    ax.set_ylim(-0.5, n1 - 0.5)
    ax.set_aspect("equal")
    names = "xyz"
    ax.set_xlabel(names[axes[0]])
    ax.set_ylabel(names[axes[1]])
    ax.set_title(label, fontsize=10)


def plot_3d(fig, d):
    ax = fig.add_subplot(2, 2, 1, projection="3d")
    occ = d["occupied"].transpose(2, 1, 0) > 0  # (x, y, z)
    ev = d["event"].transpose(2, 1, 0) == 1
    if occ.size <= 64 ** 3:
        filled = occ | ev
        colors = np.empty(occ.shape, dtype=object)
        colors[occ] = "#88888860"
        colors[ev] = "#d6272880"
        # voxel (i, j, k) spans [i, i+1]: shift by -0.5 so centres are integers
        grid = np.indices(np.array(occ.shape) + 1).astype(float) - 0.5
        ax.voxels(grid[0], grid[1], grid[2], filled, facecolors=colors, edgecolor="#44444420")
    else:
        xs, ys, zs = np.nonzero(occ)
        ax.scatter(xs, ys, zs, s=1, c=OBSTACLE, alpha=0.2)
    nr = d["event_not_reached"].transpose(2, 1, 0) > 0
    if nr.any():
        xs, ys, zs = np.nonzero(nr)
        ax.scatter(xs, ys, zs, marker="x", s=10, color=EVENT_ADD, alpha=0.45, depthshade=False)
    for _, p, kind in paths(d["run"]):
        ax.plot(p[:, 0], p[:, 1], p[:, 2], **STYLE[kind])
    ax.scatter(*d["start"], color="#2ca02c", s=40, depthshade=False)
    ax.scatter(*d["goal"], color="#d62728", marker="*", s=120, depthshade=False)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title("perspective", fontsize=10)
    projection(fig.add_subplot(2, 2, 2), d, (0, 1), "xy (top)")
    projection(fig.add_subplot(2, 2, 3), d, (0, 2), "xz (side)")
    projection(fig.add_subplot(2, 2, 4), d, (1, 2), "yz (front)")
    handles = [h for h in legend_handles(d)
               if h.get_label() != "obstacle" and not h.get_label().startswith("d <=")]
    rows = (len(handles) + 4) // 5
    fig.subplots_adjust(left=0.06, right=0.97, top=0.92, bottom=0.10 + 0.035 * rows,
                        wspace=0.25, hspace=0.3)
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=8,
               frameon=False, bbox_to_anchor=(0.5, 0.035))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--size", default="1000x800")
    ap.add_argument("--dpi", type=int, default=100)
    ap.add_argument("--title", default="")
    a = ap.parse_args(argv)
    w_px, h_px = (int(v) for v in a.size.lower().split("x"))
    out_dir = os.path.dirname(a.output) or "."
    if not os.path.isdir(out_dir):
        print(f"auvplan_plot.py: {a.output}: directory {out_dir} does not exist", file=sys.stderr)
        return 1
    try:
        d = load(a.input)
    except (OSError, ValueError, KeyError) as e:
        print(f"auvplan_plot.py: cannot read {a.input}: {e}", file=sys.stderr)
        return 1
    plt.rcParams["svg.hashsalt"] = "auvplan"
    fig = plt.figure(figsize=(w_px / a.dpi, h_px / a.dpi), dpi=a.dpi)
    if d["dim"] == 2:
        plot_2d(fig, d)
    else:
        plot_3d(fig, d)
    fig.suptitle(a.title or d.get("name") or d["scenario"], fontsize=12)
    fig.text(0.5, 0.01, caption(d), ha="center", va="bottom", fontsize=8, wrap=True)
    meta = {"Date": None} if a.output.endswith(".svg") else {"Software": None}
    try:
        fig.savefig(a.output, dpi=a.dpi, metadata=meta)
    except OSError as e:
        print(f"auvplan_plot.py: cannot write {a.output}: {e.strerror or e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
