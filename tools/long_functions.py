#!/usr/bin/env python3
"""Lists the functions and lambdas in src/ longer than a limit (default 80 lines).

A simple brace-matching scanner, not a C++ parser: comments and string literals are blanked,
then every `{` is classified by the text before it (namespace, class, function body, lambda
or plain block). A function's length runs from the first line of its declaration to its
closing brace; a lambda's from its `[`. Prints `file:line name length` per long one, where
name is as written (`Class::method`; a lambda is `<enclosing>::<lambda>`).

    python3 tools/long_functions.py [ROOT] [--limit N]   # list them (exit 0)
    python3 tools/long_functions.py --check [ROOT]        # exit 1 on one not allowed
    python3 tools/long_functions.py --self-test           # proves the scanner finds them

--check allows the functions in the table under "## Long functions" of docs/architecture.md
(rows `| `file:function` | why |`) and the lines `file:function` of
tools/long_functions_allow.txt (functions being split; meant to shrink to nothing).
"""
import os
import re
import sys
import tempfile

LIMIT = 80
SOURCES = (".cpp", ".hpp", ".inc")
CONTROL = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "alignof", "noexcept",
           "static_assert", "requires"}
SPECIFIERS = {"const", "noexcept", "override", "final", "volatile", "mutable", "try", "constexpr"}
DECL_KEYWORDS = re.compile(r"\b(namespace|class|struct|union|enum)\b")
LAMBDA_TAIL = re.compile(r"^\s*(?:mutable|constexpr|noexcept|->[^{};]*|\s)*$")


def blank(text):
    """The text with comments, string and character literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "#" and text[text.rfind("\n", 0, i) + 1:i].strip() == "":  # a preprocessor line
            j = i
            while True:
                j = text.find("\n", j)
                if j < 0 or text[j - 1] != "\\":
                    break
                j += 1
            j = n if j < 0 else j
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator (1'000)
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def matching_open(s, close_at, open_ch="(", close_ch=")"):
    """Index of the bracket that opens the one closing at close_at, or -1."""
    depth = 0
    for k in range(close_at, -1, -1):
        if s[k] == close_ch:
            depth += 1
        elif s[k] == open_ch:
            depth -= 1
            if depth == 0:
                return k
    return -1


def lambda_start(stmt):
    """Index in stmt of the `[` of a lambda whose body opens right after stmt, or -1."""
    k = stmt.rfind("]")
    if k < 0:
        return -1
    rest = stmt[k + 1:].lstrip()
    if rest.startswith("("):
        depth = 0
        for m, ch in enumerate(rest):
            depth += (ch == "(") - (ch == ")")
            if depth == 0:
                rest = rest[m + 1:]
                break
    if not LAMBDA_TAIL.match(rest):
        return -1
    start = matching_open(stmt, k, "[", "]")
    if start < 0:
        return -1
    # `name[...] {` is an array's initializer, not a lambda
    word = re.search(r"([A-Za-z_]\w*)\s*$", stmt[:start])
    if (word and word.group(1) not in ("return", "co_return", "co_yield")) or re.search(r"[)\]]\s*$", stmt[:start]):
        return -1
    return start


def strip_template(head):
    """head without a leading `template <...>` (nested angle brackets included)."""
    m = re.match(r"\s*template\s*<", head)
    if not m:
        return head
    depth = 0
    for k in range(m.end() - 1, len(head)):
        depth += (head[k] == "<") - (head[k] == ">")
        if depth == 0:
            return " " * (k + 1) + head[k + 1:]
    return head


def function_name(stmt):
    """(name, offset) of a function definition whose body opens right after stmt, else None."""
    head = re.sub(r"^(\s*(?:public|private|protected)\s*:)", lambda m: " " * len(m.group(1)), stmt)
    head = strip_template(head).rstrip()
    if not head or DECL_KEYWORDS.search(head.split("(")[0]):
        return None
    word = re.search(r"([A-Za-z_]\w*)$", head)
    if not (head[-1] in ")}" or (word and word.group(1) in SPECIFIERS) or re.search(r"\)[^()]*->[^()]*$", head)):
        return None
    paren = head.find("(")
    if paren < 0:
        return None
    op = re.search(r"((?:[A-Za-z_]\w*\s*::\s*)*operator\s*(?:\(\)|[^\s\w(]+|\s[A-Za-z_][\w:<>]*))\s*\($",
                   head[:head.find("(", paren + 1) + 1 if head.startswith("()", paren) or head[:paren].rstrip().endswith("operator") else paren + 1])
    if op:
        name = re.sub(r"\s+", "", op.group(1))
    else:
        eq = head.find("=")
        if 0 <= eq < paren:
            return None
        name_m = re.search(r"((?:[A-Za-z_]\w*\s*(?:<[^<>()]*>)?\s*::\s*)*~?[A-Za-z_]\w*)$", head[:paren].rstrip())
        if not name_m:
            return None
        name = re.sub(r"\s+", "", name_m.group(1))
    if name.split("::")[-1] in CONTROL:
        return None
    return name, len(head) - len(head.lstrip())


def scan_text(text):
    """(line, name, length) of every function and lambda in text."""
    s = blank(text)
    line_of = [0] * (len(s) + 1)
    line = 1
    for k, ch in enumerate(s):
        line_of[k] = line
        if ch == "\n":
            line += 1
    line_of[len(s)] = line
    found = []
    # Each scope: (kind, name, start line, start offset of its statement buffer)
    stack = [("decl", "", 1)]
    stmt_start = [0]  # per scope: where its current statement begins
    for k, ch in enumerate(s):
        if ch == ";":
            stmt_start[-1] = k + 1
        elif ch == "{":
            kind, enclosing = stack[-1][0], stack[-1][1]
            stmt = s[stmt_start[-1]:k]
            new = ("block", enclosing, line_of[k])
            if kind == "decl":
                fn = function_name(stmt)
                at = -1 if fn else lambda_start(stmt)
                if fn:
                    name = enclosing + "::" + fn[0] if enclosing and "::" not in fn[0] else fn[0]
                    new = ("function", name, line_of[stmt_start[-1] + fn[1]])
                elif at >= 0:  # in an initializer or a constructor's initializer list
                    owner = re.search(r"([A-Za-z_~][\w:~]*)\s*\(", strip_template(stmt))
                    name = owner.group(1) if owner else enclosing
                    new = ("lambda", (name + "::" if name else "") + "<lambda>", line_of[stmt_start[-1] + at])
                elif DECL_KEYWORDS.search(stmt) or re.search(r'\bextern\s*"', text[stmt_start[-1]:k]):
                    cls = re.search(r"\b(?:class|struct|union)\s+(?:alignas\([^)]*\)\s*)?([A-Za-z_]\w*)", stmt)
                    inner = cls.group(1) if cls else ""
                    if inner and enclosing:
                        inner = enclosing + "::" + inner
                    new = ("decl", inner or enclosing, line_of[k])
                else:
                    new = ("init", enclosing, line_of[k])
            else:
                at = lambda_start(stmt)
                if at >= 0:
                    new = ("lambda", enclosing + "::<lambda>", line_of[stmt_start[-1] + at])
                elif re.search(r"\b(?:class|struct|union)\s+[A-Za-z_]\w*[^()]*$", stmt):  # a local class
                    cls = re.search(r"\b(?:class|struct|union)\s+([A-Za-z_]\w*)[^()]*$", stmt)
                    new = ("decl", enclosing + "::" + cls.group(1), line_of[k])
            stack.append(new)
            stmt_start.append(k + 1)
        elif ch == "}":
            if len(stack) == 1:
                continue
            kind, name, start = stack.pop()
            stmt_start.pop()
            if kind in ("function", "lambda"):
                found.append((start, name, line_of[k] - start + 1))
            if kind not in ("init", "lambda"):  # these braces belong to the statement around them
                stmt_start[-1] = k + 1
    return sorted(found)


def source_files(root):
    base = os.path.join(root, "src")
    for dirpath, dirs, names in os.walk(base):
        dirs.sort()
        for n in sorted(names):
            if n.endswith(SOURCES):
                yield os.path.join(dirpath, n)


def long_functions(root, limit):
    out = []
    for path in source_files(root):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        rel = os.path.relpath(path, root)
        for line, name, length in scan_text(text):
            if length > limit:
                out.append((rel, line, name, length))
    return out


def allowed(root):
    """file:function keys allowed to be long: the architecture table and the temporary list."""
    keys = set()
    doc = os.path.join(root, "docs", "architecture.md")
    if os.path.exists(doc):
        section = False
        with open(doc, encoding="utf-8") as f:
            for line in f:
                if line.startswith("## "):
                    section = line.strip() == "## Long functions"
                elif section:
                    m = re.match(r"\|\s*`([^`]+:[^`]+)`\s*\|", line)
                    if m:
                        keys.add(m.group(1))
    temp = os.path.join(root, "tools", "long_functions_allow.txt")
    if os.path.exists(temp):
        with open(temp, encoding="utf-8") as f:
            for line in f:
                line = line.split("#", 1)[0].strip()
                if line:
                    keys.add(line)
    return keys


def check(root, limit):
    found = long_functions(root, limit)
    keys = allowed(root)
    bad = [f for f in found if "%s:%s" % (f[0], f[2]) not in keys]
    stale = sorted(keys - {"%s:%s" % (f[0], f[2]) for f in found})
    return found, bad, stale


SELF_TEST = """// a comment with { braces }
namespace uabs::demo {
namespace {
int shortOne(int x) { return x + 1; }
}  // namespace
struct Thing {
  int inlineMember() const {
%(short)s
  }
};
Thing::Thing(int a) : a_(a), b_{a} {
%(short)s
}
int longOne(int x) {
  const char* s = "}}} not a brace";
  if (x > 0) {
%(long)s
  }
  auto f = [&](int y) mutable -> int {
%(long)s
  };
  return f(x);
}
}  // namespace uabs::demo
"""


def self_test():
    body_short = "\n".join("    x += %d;" % k for k in range(10))
    body_long = "\n".join("    x += %d;" % k for k in range(LIMIT))
    text = SELF_TEST % {"short": body_short, "long": body_long}
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "src", "demo"))
        os.makedirs(os.path.join(d, "tools"))
        with open(os.path.join(d, "src", "demo", "demo.cpp"), "w") as f:
            f.write(text)
        found, bad, _ = check(d, LIMIT)
        names = sorted(f[2] for f in found)
        with open(os.path.join(d, "tools", "long_functions_allow.txt"), "w") as f:
            f.write("# being split\nsrc/demo/demo.cpp:longOne\n")
        os.makedirs(os.path.join(d, "docs"))
        with open(os.path.join(d, "docs", "architecture.md"), "w") as f:
            f.write("## Long functions\n\n| function | why |\n| --- | --- |\n"
                    "| `src/demo/demo.cpp:longOne::<lambda>` | a test |\n\n## Next\n\n"
                    "| `src/demo/demo.cpp:shortOne` | not this section |\n")
        _, bad_after, stale = check(d, LIMIT)
    all_found = sorted(n for _, n, _ in scan_text(text))
    expect_all = sorted(["shortOne", "Thing::inlineMember", "Thing::Thing", "longOne", "longOne::<lambda>"])
    if (names != ["longOne", "longOne::<lambda>"] or len(bad) != 2 or bad_after or stale
            or all_found != expect_all):
        print("self-test FAILED: long %r, not allowed %r, after allowing %r (stale %r), all %r" %
              (names, bad, bad_after, stale, all_found))
        return 1
    print("self-test passed: a long function and a long lambda are reported until allowed; short ones are not")
    return 0


def main(argv):
    args = argv[1:]
    if "--self-test" in args:
        return self_test()
    limit = LIMIT
    if "--limit" in args:
        at = args.index("--limit")
        limit = int(args[at + 1])
        del args[at:at + 2]
    checking = "--check" in args
    args = [a for a in args if a != "--check"]
    root = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    found, bad, stale = check(root, limit)
    if not checking:
        for rel, line, name, length in found:
            print("%s:%d %s %d" % (rel, line, name, length))
        return 0
    for rel, line, name, length in bad:
        print("%s:%d %s is %d lines (limit %d): split it, or list %s:%s under \"Long functions\" in "
              "docs/architecture.md with the reason" % (rel, line, name, length, limit, rel, name))
    for key in stale:
        print("note: %s is allowed but no longer over %d lines: remove it from the allow list" % (key, limit))
    if bad:
        print("%d function(s) over %d lines not allowed" % (len(bad), limit))
        return 1
    print("long functions: %d over %d lines, all allowed" % (len(found), limit))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
