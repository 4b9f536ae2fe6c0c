#!/usr/bin/env python3
"""Figures of a uabs run folder (Python 3 + matplotlib only).

  plot_results.py RUN_DIR --out PREFIX [--title T] [--rollouts 0,10,25,49]
      PREFIX_packets.png       packets per episode (mean over the N episodes of task i)
                               versus i, mean over seeds with a 10th-90th percentile band, one line per method,
                               reference policies dashed; above it, the initial trajectory
                               from CoMPS's theta_i^0 for a few i (the paper's Fig. 3 / 4)
                               (a fleet, fleet.size = U > 1: thin lines, each UABS's own packets)
  plot_results.py RUN_DIR --out PREFIX --trajectory METHOD:SEED:TASK [--net NET.xml[.gz]]
      PREFIX_trajectory.png    first and last UABS trajectory of that task over the road
                               network of its net (default: the net in config.json); a
                               fleet: one trajectory per UABS (first dashed, last solid) in
                               the colours of traffic.sumo.gui.fleet_rgba, as sumo-gui
  --dump-json FILE             also writes the plotted lines (points, colour, style) to FILE

Everything is read from the run folder (summary.json, tasks.jsonl, episodes.jsonl,
config.json), so any figure can be re-made from the folder alone.
"""
import argparse
import gzip
import json
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Run folders written before methods.json existed: the methods of that time.
LEGACY_METHODS = [
    {"name": "comps", "label": "CoMPS (meta-RL)", "colour": "tab:red", "learns": True},
    {"name": "transfer", "label": "transfer RL", "colour": "tab:blue", "learns": True},
    {"name": "conventional", "label": "conventional RL", "colour": "tab:green", "learns": True},
    {"name": "greedy", "label": "greedy (reference)", "colour": "black", "learns": False},
    {"name": "random", "label": "random (reference)", "colour": "tab:gray", "learns": False},
    {"name": "hover", "label": "hover (reference)", "colour": "tab:brown", "learns": False},
]

# traffic.sumo.gui.fleet_rgba's default (SumoGuiConfig, include/uabs/traffic/sumo_config.hpp):
# UABS u's colour in sumo-gui and in the fleet figures when the run's config.json has none.
DEFAULT_FLEET_RGBA = [[220, 20, 60, 255], [0, 160, 0, 255], [255, 140, 0, 255], [148, 0, 211, 255],
                      [0, 170, 170, 255], [139, 69, 19, 255], [255, 0, 255, 255], [128, 128, 0, 255]]


def run_methods(run_dir):
    """The run's methods (name, label, colour, learns) from its methods.json, learners first."""
    path = os.path.join(run_dir, "methods.json")
    methods = load(path) if os.path.exists(path) else LEGACY_METHODS
    return [m for m in methods if m["learns"]] + [m for m in methods if not m["learns"]]


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def load(path):
    with open(path) as f:
        return json.load(f)


def area_of(config, run_dir=None, task=None):
    """The operating area of a task (tasks.json of a SUMO run), else the configuration's."""
    a = config["task"]["area"]
    if run_dir is not None and task is not None and os.path.exists(os.path.join(run_dir, "tasks.json")):
        for t in load(os.path.join(run_dir, "tasks.json")):
            if t.get("index") == task and isinstance(t.get("area"), dict):
                a = t["area"]
    return a["x_min"], a["y_min"], a["x_max"], a["y_max"]


def sumo_of(config):
    """The configuration's scenario.sumo.traffic.sumo section ({} when absent or null)."""
    node = config
    for key in ("scenario", "sumo", "traffic", "sumo"):
        node = node.get(key) if isinstance(node, dict) else None
    return node if isinstance(node, dict) else {}


def net_file_of(run_dir, config):
    """The road net of a SUMO run: scenario.sumo.traffic.sumo.net_file, else the sumocfg's net-file."""
    sumo = sumo_of(config)
    if sumo.get("net_file"):
        return sumo["net_file"]
    cfg = sumo.get("sumocfg")
    if cfg and os.path.exists(cfg):
        for node in ET.parse(cfg).getroot().iter("net-file"):
            return os.path.join(os.path.dirname(cfg), node.get("value").split(",")[0])
    return None


def read_net(net_path):
    """Edge id -> first lane's shape [(x, y), ...], internal edges left out."""
    opener = gzip.open if net_path.endswith(".gz") else open
    with opener(net_path, "rb") as f:
        root = ET.parse(f).getroot()
    shapes = {}
    for edge in root.iter("edge"):
        if edge.get("function") == "internal":
            continue
        for lane in edge.iter("lane"):
            pts = [tuple(map(float, p.split(",")[:2])) for p in lane.get("shape", "").split()]
            if len(pts) >= 2:
                shapes[edge.get("id")] = pts
            break  # one lane per edge is enough for a map
    return shapes


def draw_net(ax, shapes, routes=()):
    for pts in shapes.values():
        xs, ys = zip(*pts)
        ax.plot(xs, ys, color="0.8", linewidth=0.6, zorder=1)
    first = True
    for route in routes:
        for e in route:
            if e in shapes:
                xs, ys = zip(*shapes[e])
                ax.plot(xs, ys, color="tab:blue", linewidth=1.4, alpha=0.45, zorder=2,
                        label="ground users' routes" if first else None)
                first = False


def task_routes(run_dir, task):
    """The ground users' routes of a synthetic task (sumo_tasks.json of the run)."""
    path = os.path.join(run_dir, "sumo_tasks.json")
    if not os.path.exists(path):
        return []
    doc = load(path)
    tasks = doc["tasks"] if isinstance(doc, dict) else doc
    for t in tasks:
        if t.get("index") == task:
            return [v.get("edges") or [v.get("from"), v.get("to")] for v in t.get("demand", {}).get("vehicles", [])]
    return []


def draw_area(ax, config, run_dir=None, task=None):
    x0, y0, x1, y1 = area_of(config, run_dir, task)
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="0.5", linewidth=0.8, linestyle=":")
    ax.set_xlim(x0 - 0.03 * (x1 - x0), x1 + 0.03 * (x1 - x0))
    ax.set_ylim(y0 - 0.03 * (y1 - y0), y1 + 0.03 * (y1 - y0))
    ax.set_aspect("equal")


def seed_curves(run_dir, method, seeds):
    """Mean packets per task i for every seed of `method` (from its tasks.jsonl)."""
    curves = []
    for seed in seeds:
        path = os.path.join(run_dir, method, "seed_%d" % seed, "tasks.jsonl")
        if os.path.exists(path):
            by_task = {t["task"]: t["mean_packets"] for t in read_jsonl(path)}
            curves.append([by_task[i] for i in sorted(by_task)])
    return curves


def uabs_curves(run_dir, method, seeds, length):
    """A fleet's per-UABS curves of `method`: for each UABS u, its mean packets per task i
    (tasks.jsonl's uabs[u].mean_packets), mean over the seeds that have every task; [] for one UABS."""
    per_seed = []
    for seed in seeds:
        path = os.path.join(run_dir, method, "seed_%d" % seed, "tasks.jsonl")
        if not os.path.exists(path):
            continue
        by_task = {t["task"]: t.get("uabs") for t in read_jsonl(path)}
        if all(by_task.get(i) for i in range(length)):
            per_seed.append([[by_task[i][u]["mean_packets"] for i in range(length)] for u in range(len(by_task[0]))])
    if not per_seed:
        return []
    return [[sum(c[u][i] for c in per_seed) / len(per_seed) for i in range(length)] for u in range(len(per_seed[0]))]


def percentile(values, q):
    """The q-quantile of `values` by linear interpolation (numpy's default), 0 <= q <= 1."""
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def band(run_dir, method, seeds, length):
    """The 10th to 90th percentile over seeds of the per-task curve: a band that, unlike
    mean +- std over bimodal seeds, never leaves the values the seeds really took."""
    curves = [c for c in seed_curves(run_dir, method, seeds) if len(c) >= length]
    if not curves:
        return None
    lo = [percentile([c[i] for c in curves], 0.1) for i in range(length)]
    hi = [percentile([c[i] for c in curves], 0.9) for i in range(length)]
    return lo, hi


def plot_packets(run_dir, out, title, rollouts, dump=None):
    summary = load(os.path.join(run_dir, "summary.json"))
    config = load(os.path.join(run_dir, "config.json"))
    methods = summary["methods"]
    comps_tasks = None
    seed0 = config["experiment"]["seeds"][0]
    path = os.path.join(run_dir, "comps", "seed_%d" % seed0, "tasks.jsonl")
    if "comps" in methods and os.path.exists(path):
        comps_tasks = {t["task"]: t for t in read_jsonl(path)}
    rollouts = [i for i in rollouts if comps_tasks and i in comps_tasks and "initial_trajectory" in comps_tasks[i]]
    n_top = len(rollouts)
    fig = plt.figure(figsize=(max(8, 2.2 * n_top), 7.5 if n_top else 5))
    if n_top:
        grid = fig.add_gridspec(2, n_top, height_ratios=[1, 1.6], hspace=0.35)
        for k, i in enumerate(rollouts):
            ax = fig.add_subplot(grid[0, k])
            draw_area(ax, config, run_dir, i)
            traj = comps_tasks[i]["initial_trajectory"]
            xs, ys = zip(*traj)
            ax.plot(xs, ys, color="black", linewidth=1.5)
            ax.plot(xs[0], ys[0], "o", color="tab:red", markersize=4)
            ax.set_title("i = %d (%s)" % (i, comps_tasks[i].get("task_id", "")), fontsize=8)
            ax.tick_params(labelsize=6)
        ax_main = fig.add_subplot(grid[1, :])
    else:
        ax_main = fig.add_subplot(1, 1, 1)
    fleet_size = 1
    for info in run_methods(run_dir):
        m = info["name"]
        if m not in methods:
            continue
        mean = methods[m]["curve_mean"]
        xs = list(range(len(mean)))
        dashed = not info["learns"]
        ax_main.plot(xs, mean, color=info["colour"], linestyle="--" if dashed else "-",
                     linewidth=1.2 if dashed else 1.8, label="%s (%d seeds)" % (info["label"], methods[m]["seeds"]))
        spread = band(run_dir, m, config["experiment"]["seeds"], len(mean)) if not dashed else None
        if spread:
            ax_main.fill_between(xs, spread[0], spread[1], color=info["colour"], alpha=0.18, linewidth=0)
        for u, curve in enumerate(uabs_curves(run_dir, m, config["experiment"]["seeds"], len(mean))):
            ax_main.plot(xs, curve, color=info["colour"], linestyle="--" if dashed else "-", linewidth=0.6,
                         alpha=0.6, gid="uabs:%s:%d" % (m, u))
            fleet_size = u + 1
    ax_main.set_xlabel("task index i")
    ax_main.set_ylabel("packets per episode (mean over N = %d episodes)" % summary["episodes"])
    note = "lines: mean over seeds\nbands: 10th to 90th\npercentile over seeds"
    if fleet_size > 1:
        note += "\nthin lines: each of the\n%d UABS's own packets,\nmean over seeds" % fleet_size
    ax_main.text(1.01, 0.0, note, transform=ax_main.transAxes, fontsize=7, color="0.35", va="bottom")
    ax_main.grid(alpha=0.3)
    ax_main.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    if title:
        fig.suptitle(title, fontsize=11)
    if n_top:
        fig.text(0.5, 0.62, "initial trajectory from CoMPS's meta-learned theta_i^0 (seed %d)" % seed0,
                 ha="center", fontsize=8)
    fig.savefig(out + "_packets.png", dpi=130, bbox_inches="tight")
    print(out + "_packets.png")
    if dump:
        dump_lines(fig, dump, {"figure": out + "_packets.png", "run_dir": run_dir, "fleet_size": fleet_size})


def trajectory_episodes(run_dir, method, seed, task):
    """The logged episodes of a task that carry trajectories: one UABS's lines with
    "trajectory", a fleet's with "uabs" (docs/logs.md, "Fleet columns") and every UABS's."""
    lines = [e for e in read_jsonl(os.path.join(run_dir, method, "seed_" + seed, "episodes.jsonl")) if e["task"] == task]
    fleet = any("uabs" in e for e in lines)
    if fleet:
        return True, [e for e in lines if e.get("uabs") and all("trajectory" in x for x in e["uabs"])]
    return False, [e for e in lines if "trajectory" in e]


def fleet_colours(config):
    """UABS u's colour (matplotlib RGBA in [0, 1]), u = 0, 1, ... repeating: the run's
    traffic.sumo.gui.fleet_rgba (config.json), else that key's default, as sumo-gui draws it."""
    rgba = (sumo_of(config).get("gui") or {}).get("fleet_rgba") or DEFAULT_FLEET_RGBA
    return [tuple(c / 255.0 for c in colour) for colour in rgba]


def trajectory_axes(run_dir, config, net, task):
    """A figure with the task's road net, ground users' routes and operating area drawn."""
    fig, ax = plt.subplots(figsize=(9, 6))
    net = net or net_file_of(run_dir, config)
    if net and os.path.exists(net):
        draw_net(ax, read_net(net), task_routes(run_dir, task))
    draw_area(ax, config, run_dir, task)
    return fig, ax


def draw_single(ax, episodes):
    """One UABS: its first (grey) and last (red) trajectory and its start."""
    first, last = episodes[0], episodes[-1]
    for e, color, label in ((first, "tab:gray", "episode %d" % first["episode"]),
                            (last, "tab:red", "episode %d" % last["episode"])):
        xs, ys = zip(*e["trajectory"])
        ax.plot(xs, ys, color=color, linewidth=1.6, label="%s: %d packets" % (label, e["packets"]), zorder=3,
                gid="trajectory:%d:0" % e["episode"])
    ax.plot(first["trajectory"][0][0], first["trajectory"][0][1], "o", color="black", zorder=4, label="p_u[0]",
            gid="start:0")
    ax.legend(fontsize=8)


def draw_fleet(ax, episodes, colours):
    """A fleet: per UABS u in its colour, the first episode's trajectory dashed and thin, the
    last's solid, its start p_u[0] a dot; the legend names UABS u and the two episodes."""
    first, last = episodes[0], episodes[-1]
    drawn = ax.get_legend_handles_labels()[0]  # the ground users' routes, if any
    handles = []
    for u in range(len(first["uabs"])):
        colour = colours[u % len(colours)]
        for e, style, width in ((first, "--", 0.9), (last, "-", 1.8)):
            xs, ys = zip(*e["uabs"][u]["trajectory"])
            line, = ax.plot(xs, ys, color=colour, linestyle=style, linewidth=width, zorder=3,
                            gid="trajectory:%d:%d" % (e["episode"], u))
        x0, y0 = first["uabs"][u]["trajectory"][0]
        ax.plot(x0, y0, "o", color=colour, markeredgecolor="black", markersize=7, zorder=4, gid="start:%d" % u)
        line.set_label("UABS %d: %d -> %d packets" % (u, first["uabs"][u]["packets"], last["uabs"][u]["packets"]))
        handles.append(line)
    handles.append(ax.plot([], [], color="0.3", linestyle="--", linewidth=0.9,
                           label="episode %d (first): %d packets" % (first["episode"], first["packets"]))[0])
    handles.append(ax.plot([], [], color="0.3", linestyle="-", linewidth=1.8,
                           label="episode %d (last): %d packets" % (last["episode"], last["packets"]))[0])
    handles.append(ax.plot([], [], "o", color="white", markeredgecolor="black", label="p_u[0]")[0])
    ax.legend(handles=handles + drawn, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)


def plot_trajectory(run_dir, out, spec, net, title, dump=None):
    method, seed, task = spec.split(":")
    config = load(os.path.join(run_dir, "config.json"))
    fleet, episodes = trajectory_episodes(run_dir, method, seed, int(task))
    if not episodes:
        sys.exit("no logged trajectory for %s (log.trajectories must be all or first_last)" % spec)
    fig, ax = trajectory_axes(run_dir, config, net, int(task))
    if fleet:
        draw_fleet(ax, episodes, fleet_colours(config))
    else:
        draw_single(ax, episodes)
    last = episodes[-1]
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if fleet:
        default = "Fleet of %d UABS, %s seed %s task %s (%s): first episode dashed, last solid" % (
            len(last["uabs"]), method, seed, task, last.get("task_id", ""))
    else:
        default = "UABS trajectory, %s seed %s task %s (%s)" % (method, seed, task, last.get("task_id", ""))
    ax.set_title(title or default)
    fig.savefig(out + "_trajectory.png", dpi=130, bbox_inches="tight")
    print(out + "_trajectory.png")
    if dump:
        dump_lines(fig, dump, {"figure": out + "_trajectory.png", "run_dir": run_dir, "trajectory": spec,
                               "net": net or net_file_of(run_dir, config), "fleet": fleet,
                               "episodes": [e["episode"] for e in (episodes[0], last)]})


def dump_lines(fig, path, what):
    """Writes what the figure drew: every line with a gid (its points, colour, style, label)."""
    lines = []
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_gid():
                lines.append({"gid": line.get_gid(), "label": line.get_label(),
                              "xy": [[float(x), float(y)] for x, y in line.get_xydata()],
                              "colour": list(matplotlib.colors.to_rgba(line.get_color())),
                              "linestyle": line.get_linestyle(), "linewidth": line.get_linewidth()})
    with open(path, "w") as f:
        json.dump(dict(what, lines=lines), f, indent=1)
    print(path)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--out", required=True, help="output prefix, e.g. docs/figures/toy")
    p.add_argument("--title", default="")
    p.add_argument("--rollouts", default="0,5,10,25,49", help="task indices of the initial-trajectory panels")
    p.add_argument("--trajectory", help="METHOD:SEED:TASK: plot that task's trajectories over its net instead")
    p.add_argument("--net", help="net file for --trajectory (default: from the run's configuration)")
    p.add_argument("--dump-json", help="also write the figure's data lines (points, colour, style) to this JSON file")
    a = p.parse_args()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    if a.trajectory:
        plot_trajectory(a.run_dir, a.out, a.trajectory, a.net, a.title, a.dump_json)
    else:
        plot_packets(a.run_dir, a.out, a.title, [int(x) for x in a.rollouts.split(",") if x != ""], a.dump_json)


if __name__ == "__main__":
    main()
