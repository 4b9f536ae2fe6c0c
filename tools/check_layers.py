#!/usr/bin/env python3
"""Checks that every include between the project's layers points down, and (--namespaces)
that every layer declares only its own namespace.

Layers are the folders include/uabs/<layer>/ and src/<layer>/; a file of layer A may
include "uabs/<B>/..." only when B is A itself or one of A's allowed layers below.
Exit status 0 when every arrow points down, 1 with one line per upward arrow otherwise.

With --namespaces, every namespace a file of layer A opens must be uabs::A or lie inside
it (uabs::A::detail, an anonymous namespace inside uabs::A); core's are uabs itself and
namespaces of uabs that are no layer's (uabs::config). Known exceptions, waiting for a
rename, are the lines `<layer> <namespace>` of tools/namespace_exceptions.txt: the check
passes with them and fails on any other.

    python3 tools/check_layers.py [ROOT]                   # ROOT: the repository (default: this one)
    python3 tools/check_layers.py --self-test              # proves the check fails on an upward arrow
    python3 tools/check_layers.py --namespaces [ROOT]      # the namespace check
    python3 tools/check_layers.py --namespaces --self-test # proves it fails on a foreign namespace
"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from long_functions import blank  # noqa: E402  (comments and strings blanked)

# Each layer and the layers it may include (besides itself); the order of docs/architecture.md.
ALLOWED = {
    "core": set(),
    "dist": {"core"},
    "traffic": {"core"},
    "radio": {"core"},
    "env": {"core", "traffic", "radio"},
    "policy": {"core"},
    "learn": {"core", "traffic", "radio", "env", "policy"},
    "tasks": {"core", "traffic", "radio", "env"},
    "runner": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "dist"},
    "experiment": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "dist"},
    "service": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "dist"},
    "live": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "service", "dist"},
    "cli": {"core", "traffic", "radio", "env", "policy", "learn", "tasks", "runner", "experiment", "service", "live", "dist"},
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


NAMESPACE_TOKEN = re.compile(r"\bnamespace\s+((?:inline\s+)?[A-Za-z_][\w:]*)?\s*\{|[{}]")


def namespaces_in(text):
    """(line, namespace) of every namespace the text opens, as the full path (anonymous: {anonymous})."""
    s = blank(text)
    stack = []
    out = []
    for m in NAMESPACE_TOKEN.finditer(s):
        token = m.group(0)
        if token == "}":
            if stack:
                stack.pop()
        elif token == "{":
            stack.append(None)
        else:
            name = (m.group(1) or "{anonymous}").replace("inline", "").strip()
            outer = next((n for n in reversed(stack) if n is not None), "")
            path = outer + "::" + name if outer else name
            stack.append(path)
            out.append((s.count("\n", 0, m.start()) + 1, path))
    return out


def namespace_allowed(layer, path):
    parts = path.split("::")
    if layer == "core":  # the project's root namespace and those of uabs that are no layer
        return parts[0] == "uabs" and (len(parts) == 1 or parts[1] not in ALLOWED)
    return parts[:2] == ["uabs", layer]


def read_exceptions(root):
    """{(layer, namespace)} from tools/namespace_exceptions.txt (`layer namespace` per line, # comments)."""
    out = set()
    path = os.path.join(root, "tools", "namespace_exceptions.txt")
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                words = line.split("#", 1)[0].split()
                if len(words) == 2:
                    out.add((words[0], words[1]))
    return out


def check_namespaces(root):
    """(problems, stale exceptions): namespaces a layer declares that are not its own."""
    exceptions = read_exceptions(root)
    used = set()
    problems = []
    for layer, path in layer_files(root):
        if layer not in ALLOWED:
            continue  # check() reports the folder
        with open(path, encoding="utf-8", errors="replace") as f:
            found = namespaces_in(f.read())
        foreign = set()  # this file's foreign openings: one line for each, not for what is inside them
        for line, ns in found:
            if namespace_allowed(layer, ns):
                continue
            outer = [ns.rsplit("::", k)[0] for k in range(1, ns.count("::") + 1)]
            excused = next(((layer, e) for e in [ns] + outer if (layer, e) in exceptions), None)
            if excused:
                used.add(excused)
                continue
            if any(o in foreign for o in outer):
                continue
            foreign.add(ns)
            own = "uabs" if layer == "core" else "uabs::" + layer
            problems.append("%s:%d: layer %s declares namespace %s (its own is %s)" %
                            (os.path.relpath(path, root), line, layer, ns, own))
    return problems, sorted(exceptions - used)


def self_test_namespaces():
    with tempfile.TemporaryDirectory() as d:
        for layer in ("env", "learn", "core"):
            os.makedirs(os.path.join(d, "src", layer))
        os.makedirs(os.path.join(d, "tools"))
        with open(os.path.join(d, "src", "env", "ok.cpp"), "w") as f:
            f.write("namespace uabs::env {\nnamespace {\n}\nnamespace detail {\n}\n"
                    "// namespace uabs::learn {\nconst char* s = \"namespace uabs::learn {\";\n}\n")
        with open(os.path.join(d, "src", "core", "ok.cpp"), "w") as f:
            f.write("namespace uabs {\nnamespace {\n}\n}\nnamespace uabs::config {\n}\n")
        ok, _ = check_namespaces(d)
        with open(os.path.join(d, "src", "learn", "bad.cpp"), "w") as f:
            f.write("namespace uabs::learn {\n}\nnamespace uabs::env {\nnamespace {\n}\n}\nnamespace uabs::radio::detail {\n}\n")
        bad, _ = check_namespaces(d)
        with open(os.path.join(d, "tools", "namespace_exceptions.txt"), "w") as f:
            f.write("# known\nlearn uabs::env\nlearn uabs::radio\nenv uabs::policy\n")
        excused, stale = check_namespaces(d)
    if (ok or len(bad) != 2 or "bad.cpp:3: layer learn declares namespace uabs::env " not in bad[0]
            or "bad.cpp:7: layer learn declares namespace uabs::radio::detail " not in bad[1] or excused
            or stale != [("env", "uabs::policy")]):
        print("self-test FAILED: own %r, foreign %r, with exceptions %r (stale %r)" % (ok, bad, excused, stale))
        return 1
    print("self-test passed: a layer's own namespaces are accepted, a foreign one is reported unless listed")
    return 0


def main_namespaces(argv):
    if "--self-test" in argv:
        return self_test_namespaces()
    rest = [a for a in argv[1:] if a != "--namespaces"]
    root = rest[0] if rest else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems, stale = check_namespaces(root)
    for p in problems:
        print(p)
    for layer, ns in stale:
        print("note: the exception '%s %s' is no longer needed: remove it from tools/namespace_exceptions.txt" %
              (layer, ns))
    if problems:
        print("%d namespace declaration(s) outside their layer's namespace" % len(problems))
        return 1
    print("namespaces: every layer declares its own (%d known exception(s) in tools/namespace_exceptions.txt)" %
          (len(read_exceptions(root)) - len(stale)))
    return 0


def main(argv):
    if "--namespaces" in argv:
        return main_namespaces(argv)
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
