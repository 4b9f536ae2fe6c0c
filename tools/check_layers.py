#!/usr/bin/env python3
"""Checks that every include between the project's layers points down.

Layers are the folders include/uabs/<layer>/ and src/<layer>/; a file of layer A may
include "uabs/<B>/..." only when B is A itself or one of A's allowed layers below.
Exit status 0 when every arrow points down, 1 with one line per upward arrow otherwise.

    python3 tools/check_layers.py [ROOT]      # ROOT: the repository (default: this one)
    python3 tools/check_layers.py --self-test # proves the check fails on an upward arrow
"""
import os
import re
import sys
import tempfile

# Each layer and the layers it may include (besides itself); the order of docs/architecture.md.
ALLOWED = {
    "core": set(),
    "traffic": {"core"},
    "radio": {"core"},
    "env": {"core", "traffic", "radio"},
    "policy": {"core"},
    "learn": {"core", "traffic", "radio", "env", "policy"},
    "tasks": {"core", "traffic", "radio", "env"},
    "runner": {"core", "traffic", "radio", "env", "policy", "learn", "tasks"},
    "experiment": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner"},
    "service": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner"},
    "live": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "service"},
    "cli": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "experiment", "service", "live"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"uabs/([a-z_]+)/')
SOURCES = (".hpp", ".cpp", ".inc", ".h")


def layer_files(root):
    for top in ("include/uabs", "src"):
        base = os.path.join(root, top)
        if not os.path.isdir(base):
            continue
        for layer in sorted(os.listdir(base)):
            folder = os.path.join(base, layer)
            if not os.path.isdir(folder):
                continue
            for dirpath, _, names in os.walk(folder):
                for n in sorted(names):
                    if n.endswith(SOURCES):
                        yield layer, os.path.join(dirpath, n)


def check(root):
    problems = []
    arrows = set()
    for layer, path in layer_files(root):
        if layer not in ALLOWED:
            problems.append("%s: folder '%s' is no known layer (add it to tools/check_layers.py)" %
                            (os.path.relpath(path, root), layer))
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                to = m.group(1)
                arrows.add((layer, to))
                if to != layer and to not in ALLOWED[layer]:
                    problems.append("%s:%d: layer %s includes %s (an arrow that points up)" %
                                    (os.path.relpath(path, root), number, layer, to))
    return problems, arrows


def self_test():
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "src", "env"))
        os.makedirs(os.path.join(d, "src", "learn"))
        with open(os.path.join(d, "src", "learn", "ok.cpp"), "w") as f:
            f.write('#include "uabs/env/uabs_env.hpp"\n')
        ok, _ = check(d)
        with open(os.path.join(d, "src", "env", "bad.cpp"), "w") as f:
            f.write('#include "uabs/learn/method.hpp"\n')
        bad, _ = check(d)
    if ok or len(bad) != 1 or "env includes learn" not in bad[0]:
        print("self-test FAILED: downward %r, upward %r" % (ok, bad))
        return 1
    print("self-test passed: a downward include is accepted, an upward one is reported")
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems, arrows = check(root)
    for p in problems:
        print(p)
    if problems:
        print("%d include(s) point up" % len(problems))
        return 1
    print("layers: %d arrows between layers, all pointing down" % len({a for a in arrows if a[0] != a[1]}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
