#!/usr/bin/env python3
"""The workspace's package dependency graph, from the CMake (colcon reads the find_package /
dvpf_find_package calls), as the Markdown block docs/ARCHITECTURE.md keeps.

  scripts/package_graph.py            prints the block
  scripts/package_graph.py --check F  exits 1 (and prints both) when F's block differs

Only DVPF packages are shown; dvpf_cmake is left out (every package depends on it), and the
test-only dvpf_testing is named once, with the packages whose tests use it.
"""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BEGIN = "<!-- package-graph:begin (scripts/package_graph.py) -->"
END = "<!-- package-graph:end -->"


def graph():
    dot = subprocess.run(
        ["colcon", "graph", "--base-paths", "src", "test", "--dot"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout
    nodes = re.findall(r'^\s*"([^"]+)";$', dot, re.M)
    deps = {n: set() for n in nodes}
    for a, b in re.findall(r'^\s*"([^"]+)" -> "([^"]+)"', dot, re.M):
        deps.setdefault(a, set()).add(b)
    skip = {"dvpf_cmake"}
    lines = ["```", "package                  : the DVPF packages it depends on (direct)"]
    # dvpf_testing is found only inside if(BUILD_TESTING) (test support, never linked by
    # product code); colcon cannot tell such a dependency from a build one, so it is listed once
    # here rather than beside nearly every package.
    test_only = {"dvpf_testing"}
    for name in sorted(n for n in deps if n not in skip):
        direct = sorted(d for d in deps[name] if d not in skip and d not in test_only)
        lines.append(f"{name:24s} : {', '.join(direct) if direct else '(none)'}")
    users = sorted(n for n in deps if test_only & deps[n])
    lines.append("")
    lines.append("tests only (found inside if(BUILD_TESTING)): dvpf_testing, by " + ", ".join(users))
    lines.append("```")
    return "\n".join(lines)


def main():
    block = graph()
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        text = pathlib.Path(sys.argv[2]).read_text()
        m = re.search(re.escape(BEGIN) + r"\n(.*?)\n" + re.escape(END), text, re.S)
        if not m:
            print(f"{sys.argv[2]}: no package-graph block", file=sys.stderr)
            return 1
        if m.group(1).strip() != block.strip():
            print(f"{sys.argv[2]}: the package graph is out of date; it should read:\n{block}",
                  file=sys.stderr)
            return 1
        return 0
    print(BEGIN)
    print(block)
    print(END)
    return 0


if __name__ == "__main__":
    sys.exit(main())
