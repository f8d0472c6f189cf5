#!/usr/bin/env python3
"""Draws an auvplan run move by move: `auvplan plot --animate/--frames`
calls this with the JSON of the run and its timeline.

    auvplan_animate.py MAP.json [--gif OUT.gif] [--frames DIR] [--every N]
                       [--fps F] [--size WxH] [--dpi N] [--title T]

One frame per N moves (and always the first and the last): the true map
(light grey where the planner does not know it yet, dark grey where it
does), cells that changed since the previous frame (red: blocked, green:
freed), for sensor missions the cells the sonar has not seen yet (blue-grey)
and its footprint (range circle or field-of-view wedge), the path flown so
far (black), the plan being followed (orange after a replan, blue before),
the vehicle, the goal, and a caption with the move, the replans so far and
the last replan's work. 3D runs are drawn as the horizontal slice at the
vehicle's depth (the paths projected onto it). GIF through Pillow
(Debian: python3-pil, which python3-matplotlib depends on); frames as
frame_00000.png ... for video tools.
"""
import argparse
import json
import os
import sys

EXIT_NO_MODULES = 4  # as auvplan_plot.py; tools/cli/cmd_plot.cpp reads it
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.animation import PillowWriter
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Wedge
except ImportError as e:
    print(f"auvplan_animate.py: {e} (Debian: apt-get install python3-matplotlib python3-numpy "
          "python3-pil)", file=sys.stderr)
    sys.exit(EXIT_NO_MODULES)

UNSEEN = "#d5dde8"
UNKNOWN_OBSTACLE = "#b9b9b9"
KNOWN_OBSTACLE = "#4d4d4d"
CHANGED_BLOCKED = "#d62728"
CHANGED_FREED = "#2ca02c"
FLOWN = "#111111"
INITIAL = "#1f77b4"
REPLAN = "#ff7f0e"
SENSOR = "#2a6fb0"


def replay(changes):
    """A change list [[move, cell, blocked], ...] as three arrays."""
    if not changes:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0, np.uint8)
    a = np.asarray(changes, dtype=np.int64).reshape(-1, 3)
    return a[:, 0], a[:, 1], a[:, 2].astype(np.uint8)


class MapAt:
    """The map after a given move, from a change list (moves ascending)."""

    def __init__(self, changes, n):
        self.moves, self.cells, self.values = replay(changes)
        self.state = np.zeros(n, np.uint8)
        self.applied = 0

    def advance(self, move):
        """Applies the changes up to `move`; returns the cells changed."""
        end = int(np.searchsorted(self.moves, move, side="right"))
        cells = self.cells[self.applied:end]
        self.state[cells] = self.values[self.applied:end]
        changed = cells, self.values[self.applied:end]
        self.applied = end
        return changed


def plans_by_move(run):
    """[(from_move, cells, kind)]: the plan the vehicle follows from each move on."""
    out = []
    if run.get("initial", {}).get("path"):
        out.append((0, np.asarray(run["initial"]["path"], float), "initial"))
    for rp in run.get("replans", []):
        if rp.get("path"):
            out.append((rp["after_moves"], np.asarray(rp["path"], float), "replan"))
    return out


def frame_moves(total, every):
    moves = list(range(0, total + 1, every))
    if moves[-1] != total:
        moves.append(total)
    return moves


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input")
    ap.add_argument("--gif")
    ap.add_argument("--frames")
    ap.add_argument("--every", type=int, default=0, help="moves per frame (0: at most 120 frames)")
    ap.add_argument("--fps", type=float, default=8.0)
    ap.add_argument("--size", default="800x720")
    ap.add_argument("--dpi", type=int, default=100)
    ap.add_argument("--title", default="")
    a = ap.parse_args(argv)
    if not a.gif and not a.frames:
        print("auvplan_animate.py: need --gif OUT.gif or --frames DIR", file=sys.stderr)
        return 2
    try:
        with open(a.input, encoding="utf-8") as f:
            d = json.load(f)
        tl = d["timeline"]
    except (OSError, ValueError, KeyError) as e:
        print(f"auvplan_animate.py: cannot read {a.input}: {e}", file=sys.stderr)
        return 1
    if a.gif and not os.path.isdir(os.path.dirname(a.gif) or "."):
        print(f"auvplan_animate.py: {a.gif}: directory {os.path.dirname(a.gif)} does not exist",
              file=sys.stderr)
        return 1
    if a.frames:
        try:
            os.makedirs(a.frames, exist_ok=True)
        except OSError as e:
            print(f"auvplan_animate.py: {a.frames}: {e.strerror or e}", file=sys.stderr)
            return 1

    size = d["size"] + ([1] if d["dim"] == 2 else [])
    W, H, D = size
    n = W * H * D
    run = d["run"]
    flown = np.asarray(run["executed"]["path"], float)
    total = len(flown) - 1
    every = a.every if a.every > 0 else max(1, -(-total // 120))
    moves = frame_moves(total, every)
    truth = MapAt(tl["truth"], n)
    known = MapAt(tl["known"], n)
    seen_at = np.asarray(tl["seen_at"], np.int64) if tl.get("seen_at") else None
    sensor = tl.get("sensor")
    plans = plans_by_move(run)
    replans = run.get("replans", [])

    w_px, h_px = (int(v) for v in a.size.lower().split("x"))
    fig = plt.figure(figsize=(w_px / a.dpi, h_px / a.dpi), dpi=a.dpi)
    ax = fig.add_axes([0.08, 0.17, 0.88, 0.74])
    ext = (-0.5, W - 0.5, -0.5, H - 0.5)

    blank = np.full((H, W), np.nan)
    im_unseen = ax.imshow(blank, origin="lower", extent=ext, interpolation="nearest",
                          cmap=ListedColormap([UNSEEN]), vmin=0, vmax=1, zorder=1)
    im_truth = ax.imshow(blank, origin="lower", extent=ext, interpolation="nearest",
                         cmap=ListedColormap([UNKNOWN_OBSTACLE]), vmin=0, vmax=1, zorder=2)
    im_known = ax.imshow(blank, origin="lower", extent=ext, interpolation="nearest",
                         cmap=ListedColormap([KNOWN_OBSTACLE]), vmin=0, vmax=1, zorder=3)
    im_new = ax.imshow(blank, origin="lower", extent=ext, interpolation="nearest",
                       cmap=ListedColormap([CHANGED_FREED, CHANGED_BLOCKED]), vmin=0, vmax=1,
                       zorder=4)
    (ln_plan,) = ax.plot([], [], linewidth=1.8, zorder=6)
    (ln_flown,) = ax.plot([], [], color=FLOWN, linewidth=3.0, zorder=7)
    (pt_vehicle,) = ax.plot([], [], "o", color=FLOWN, markersize=7, zorder=9)
    ax.plot(d["goal"][0], d["goal"][1], "*", color="#d62728", markersize=15, zorder=9)
    ax.plot(d["start"][0], d["start"][1], "o", color="#2ca02c", markersize=8, zorder=8)
    ax.set_xlim(-0.5, W - 0.5)
    ax.set_ylim(-0.5, H - 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")
    handles = [Patch(color=KNOWN_OBSTACLE, label="obstacle the planner knows"),
               Patch(color=UNKNOWN_OBSTACLE, label="obstacle it does not know"),
               Patch(color=CHANGED_BLOCKED, label="learned or changed this frame")]
    if seen_at is not None:
        handles.append(Patch(color=UNSEEN, label="not seen by the sonar yet"))
        handles.append(Line2D([], [], color=SENSOR, linestyle="--", label="sonar footprint"))
    handles += [Line2D([], [], color=FLOWN, linewidth=3.0, label="flown"),
                Line2D([], [], color=INITIAL, label="initial plan"),
                Line2D([], [], color=REPLAN, label="replanned")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=7, frameon=False,
               bbox_to_anchor=(0.5, 0.055))
    footprint = []
    fig.suptitle(a.title or d.get("name") or d["scenario"], fontsize=12)
    text = fig.text(0.5, 0.02, "", ha="center", va="bottom", fontsize=9)

    writer = None
    if a.gif:  # written beside the output and renamed when complete
        part = os.path.join(os.path.dirname(a.gif) or ".",
                            "." + os.path.basename(a.gif) + ".part.gif")
        writer = PillowWriter(fps=a.fps)
        writer.setup(fig, part, dpi=a.dpi)
    prev_state = truth.state.copy()
    for k, m in enumerate(moves):
        truth.advance(m)
        known.advance(m)
        v = flown[m]
        z = int(v[2]) if D > 1 else 0

        def layer(a):  # the slice at the vehicle's depth, (H, W)
            return a.reshape(D, H, W)[z]

        unknown = (truth.state == 1) & (known.state == 0)
        im_truth.set_data(np.where(layer(unknown), 1.0, np.nan))
        im_known.set_data(np.where(layer(known.state) == 1, 1.0, np.nan))
        if seen_at is not None:
            unseen = (seen_at < 0) | (seen_at > m)
            im_unseen.set_data(np.where(layer(unseen), 1.0, np.nan))
        # cells whose planner state changed since the previous frame
        diff = known.state != prev_state
        new = np.full(n, np.nan)
        new[diff] = known.state[diff]
        prev_state = known.state.copy()
        im_new.set_data(layer(new))
        ln_flown.set_data(flown[: m + 1, 0], flown[: m + 1, 1])
        pt_vehicle.set_data([v[0]], [v[1]])
        plan = None
        for from_move, cells, kind in plans:
            if from_move <= m:
                plan = (from_move, cells, kind)
        done = sum(1 for rp in replans if rp["after_moves"] <= m)
        if plan is not None:
            from_move, cells, kind = plan
            ahead = cells[min(len(cells) - 1, m - from_move):]
            ln_plan.set_data(ahead[:, 0], ahead[:, 1])
            ln_plan.set_color(INITIAL if kind == "initial" else REPLAN)
        for patch in footprint:
            patch.remove()
        footprint.clear()
        if sensor:
            r = sensor["range"]
            fov = sensor.get("fov", 360.0)
            heading = flown[m] - flown[m - 1] if m > 0 else None
            if fov >= 360.0 or heading is None or not np.any(heading[:2]):
                patch = Circle((v[0], v[1]), r, fill=False, color=SENSOR, linewidth=1.2,
                               linestyle="--", zorder=8)
            else:
                ang = np.degrees(np.arctan2(heading[1], heading[0]))
                patch = Wedge((v[0], v[1]), r, ang - fov / 2, ang + fov / 2, fill=False,
                              color=SENSOR, linewidth=1.2, linestyle="--", zorder=8)
            ax.add_patch(patch)
            footprint.append(patch)
        last = [rp for rp in replans if rp["after_moves"] <= m]
        work = ""
        if last:
            rp = last[-1]
            work = (f"; last replan after move {rp['after_moves']}: "
                    f"{rp['expansions']} expansions")
        where = f", slice z = {z}" if D > 1 else ""
        text.set_text(f"move {m} of {total}{where}, {done} replan(s){work}")
        if writer is not None:
            writer.grab_frame()
        if a.frames:
            try:
                fig.savefig(os.path.join(a.frames, f"frame_{k:05d}.png"), dpi=a.dpi,
                            metadata={"Software": None})
            except OSError as e:
                print(f"auvplan_animate.py: cannot write a frame in {a.frames}: "
                      f"{e.strerror or e}", file=sys.stderr)
                return 1
    if writer is not None:
        try:
            writer.finish()
            os.replace(part, a.gif)
        except OSError as e:
            print(f"auvplan_animate.py: cannot write {a.gif}: {e.strerror or e}",
                  file=sys.stderr)
            return 1
    print(f"auvplan_animate.py: {len(moves)} frames ({every} move(s) each)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
