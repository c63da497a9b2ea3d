#!/usr/bin/env python3
"""Checks what the docker runtime stage promises, without a Docker engine: the installed
workspace (the folder the runtime image copies) runs on its own plus the Debian packages the
runtime stage installs.

  scripts/check_runtime_stage.py INSTALL_BASE docker/runtime-packages.txt

1. Every ELF file in INSTALL_BASE (executables and shared libraries) resolves every library
   with an empty environment (no LD_LIBRARY_PATH, no setup.bash): ldd reports none missing.
2. Every library it links directly (DT_NEEDED) outside INSTALL_BASE belongs to a Debian
   package that the runtime stage installs (runtime-packages.txt; apt brings their own
   dependencies) or that every Debian image has (libc6, libgcc-s1, libstdc++6, zlib1g):
   dpkg -S names the package; and the list names no package nothing needs.
3. Every executable in INSTALL_BASE/*/bin answers --help with exit status 0, with an empty
   environment but PATH.

Exit status 1 with one line per problem; 0 and a summary otherwise.
"""
import os
import pathlib
import re
import subprocess
import sys

BASE_IMAGE = {"libc6", "libgcc-s1", "libstdc++6", "zlib1g"}
# Packages the runtime stage installs for what the nodes run, not link (the network tools of
# the deployment drills, python for the scripts).
RUNTIME_TOOLS = {"iproute2", "ca-certificates"}


def is_elf(p: pathlib.Path) -> bool:
    try:
        with open(p, "rb") as f:
            return f.read(4) == b"\x7fELF"
    except OSError:
        return False


def owner_package(lib: str, cache: dict) -> str:
    real = os.path.realpath(lib)
    if real in cache:
        return cache[real]
    candidates = [lib, real]
    for c in list(candidates):  # merged /usr: dpkg knows one of /lib and /usr/lib
        if c.startswith("/usr/"):
            candidates.append(c[4:])
        else:
            candidates.append("/usr" + c)
    pkg = ""
    for c in candidates:
        r = subprocess.run(["dpkg", "-S", c], capture_output=True, text=True)
        if r.returncode == 0 and r.stdout:
            pkg = r.stdout.split(":")[0].strip()
            break
    cache[real] = pkg
    return pkg


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    base = pathlib.Path(sys.argv[1]).resolve()
    listed = set()
    for line in pathlib.Path(sys.argv[2]).read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            listed.update(line.split())
    env = {"PATH": "/usr/bin:/bin:/usr/sbin:/sbin"}
    problems = []
    elves = [p for p in base.rglob("*") if p.is_file() and not p.is_symlink() and is_elf(p)]
    cache: dict = {}
    needed = set()
    for p in elves:
        d = subprocess.run(["readelf", "-d", str(p)], capture_output=True, text=True)
        direct = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", d.stdout))
        r = subprocess.run(["ldd", str(p)], capture_output=True, text=True, env=env)
        if r.returncode != 0 and "not a dynamic executable" in (r.stdout + r.stderr):
            continue  # a static archive member or the like
        for line in r.stdout.splitlines():
            if "not found" in line:
                problems.append(f"{p.relative_to(base)}: {line.strip()}")
                continue
            m = re.match(r"\s*(\S+) => (/\S+)", line)
            if not m or m.group(1) not in direct or m.group(2).startswith(str(base)):
                continue
            m = re.match(r"\s*\S+ => (/\S+)", line)
            pkg = owner_package(m.group(1), cache)
            if not pkg:
                problems.append(f"{p.relative_to(base)}: {m.group(1)} belongs to no Debian package")
            else:
                needed.add(pkg)
    for pkg in sorted(needed - listed - BASE_IMAGE):
        problems.append(f"runtime package missing from {sys.argv[2]}: {pkg}")
    for pkg in sorted(listed - needed - RUNTIME_TOOLS):
        problems.append(f"{sys.argv[2]} lists {pkg}, which no installed file links")
    exes = sorted(p for p in base.glob("*/bin/*") if p.is_file() and os.access(p, os.X_OK)
                  and is_elf(p))
    for exe in exes:
        r = subprocess.run([str(exe), "--help"], capture_output=True, text=True, env=env,
                           timeout=60)
        if r.returncode != 0:
            problems.append(f"{exe.relative_to(base)} --help: exit status {r.returncode}: "
                            f"{(r.stderr or r.stdout).strip()[:200]}")
    for p in problems:
        print(p)
    print(f"checked {len(elves)} ELF files and {len(exes)} executables in {base}; "
          f"{len(needed)} Debian runtime packages needed: {' '.join(sorted(needed))}; "
          f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
