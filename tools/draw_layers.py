#!/usr/bin/env python3
"""Draws the layers and the include arrows between them, measured from the code.

    /usr/bin/python3 tools/draw_layers.py docs/figures/layers.png

Boxes are the layers (folders include/uabs/<layer>/ and src/<layer>/), drawn bottom-up
in the order of tools/check_layers.py; an arrow A -> B means some file of A includes a
header of B. Arrows that skip a level are drawn thin and grey, so the picture stays legible.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layers  # noqa: E402

# (layer, row, column): row 0 at the bottom.
PLACES = [("core", 0, 1.5), ("traffic", 1, 0.5), ("radio", 1, 2.5), ("dist", 1, 3.4), ("env", 2, 1.5), ("policy", 2, 3.2),
          ("tasks", 3, 0.5), ("learn", 3, 2.5), ("runner", 4, 1.5), ("experiment", 5, 0.7), ("service", 5, 2.3),
          ("live", 6, 2.6), ("cli", 7, 1.5)]
NOTES = {"traffic": "positions: scripted,\nSUMO (libsumo / TraCI), traces", "radio": "channel eqs. (1)-(7)",
         "dist": "ranks: serial, MPI;\nrank-order reduction",
         "env": "the UABS task: state,\nactions, reward", "policy": "softmax MLP", "tasks": "task kinds registry",
         "learn": "episode loop,\nmethod registry", "runner": "config, task runner,\nlogs",
         "experiment": "uabs experiment", "service": "uabs serve", "live": "uabs live",
         "cli": "the uabs binary"}


def main(out):
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems, arrows = check_layers.check(root)
    pos = {name: (col * 2.2, row * 1.25) for name, row, col in PLACES}
    rows = {name: row for name, row, _ in PLACES}
    fig, ax = plt.subplots(figsize=(9, 8.5))
    for a, b in sorted(arrows):
        if a == b or a not in pos or b not in pos:
            continue
        (x0, y0), (x1, y1) = pos[a], pos[b]
        direct = rows[a] - rows[b] <= 1
        ax.annotate("", xy=(x1, y1 + 0.28), xytext=(x0, y0 - 0.28),
                    arrowprops=dict(arrowstyle="-|>", color="black" if direct else "0.75",
                                    lw=1.3 if direct else 0.6, shrinkA=0, shrinkB=0))
    for name, (x, y) in pos.items():
        ax.add_patch(plt.Rectangle((x - 0.85, y - 0.28), 1.7, 0.56, facecolor="#e8eef7", edgecolor="#34495e"))
        ax.text(x, y + 0.07, name, ha="center", va="center", fontsize=11, weight="bold")
        ax.text(x, y - 0.15, NOTES.get(name, ""), ha="center", va="center", fontsize=6.5)
    ax.set_xlim(-1.2, 8.4)
    ax.set_ylim(-0.6, 8.1)
    ax.axis("off")
    status = "every include points down" if not problems else "%d includes point UP" % len(problems)
    ax.set_title("uabs layers: A -> B when A includes B (%s)" % status, fontsize=10)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/figures/layers.png")
