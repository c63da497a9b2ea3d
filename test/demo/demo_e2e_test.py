#!/usr/bin/env python3
"""End-to-end test of `./dvpf demo --quick` (scripts/demo.sh): runs the demo script on the
installed executables and checks what a person would look at.

- the demo exits 0 with one progress line per stage (13 stages) and no stage failed;
- the report's tables have numbers (Table 1, Table 2, the closed-loop table, the offline
  rollouts of the policy learned over DDS);
- the DDS flights flew: the expert's demonstration goes around the circle (progress along its
  own path, distance travelled), the learned flights have poses, commands and a flight time,
  the vehicle moved;
- every figure the report names exists and is a PNG of real size;
- report.html opens in headless Chromium with every image decoded and non-empty, and its
  screenshot is not blank;
- no process the demo started is left (every one carries DVPF_DEMO_RUN_ID in its environment).

With --interrupt-in STAGE: Ctrl-C (SIGINT to the demo's process group, as a terminal sends
it) a few seconds into that stage; the demo must exit 130 within 30 s, name the stage, and
leave no process behind.

With --fail-at STAGE: that stage fails on purpose (DVPF_DEMO_FAIL_AT); the demo must exit 1
naming the stage and the reason, and leave no process behind.

usage: demo_e2e_test.py --root REPO [--path-dir DIR]... [--keep] [--interrupt-in STAGE]
                        [--fail-at STAGE]
Exit 0 when every check holds; prints "N passed, M failed".
"""
import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import uuid

CHECKS = []


def check(name, ok, detail=""):
    CHECKS.append((name, bool(ok)))
    print(f"[{'PASS' if ok else 'FAIL'}] {name}" + (f": {detail}" if detail else ""), flush=True)
    return ok


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def token_processes(token):
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/environ", "rb") as f:
                env = f.read().split(b"\0")
            if f"DVPF_DEMO_RUN_ID={token}".encode() in env:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    found.append((int(pid), f.read().replace(b"\0", b" ").decode(errors="replace")))
        except OSError:
            continue
    return found


def table_rows(md, header_start):
    """Rows (lists of cells) of the first table whose header line starts with header_start."""
    lines = md.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(header_start):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip().strip("|").split("|")])
            return rows
    return []


NUM = re.compile(r"-?\d+(\.\d+)?")


def first_float(text):
    m = NUM.search(text.replace("*", ""))
    return float(m.group(0)) if m else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--path-dir", action="append", default=[])
    ap.add_argument("--keep", action="store_true", help="keep the output folder")
    ap.add_argument("--timeout-s", type=float, default=420.0)
    ap.add_argument("--interrupt-in", default="")
    ap.add_argument("--fail-at", default="")
    args = ap.parse_args()
    if args.interrupt_in:
        return interrupt(args)
    if args.fail_at:
        return fail_at(args)

    out = tempfile.mkdtemp(prefix="dvpf_demo_e2e_")
    token = "e2e-" + uuid.uuid4().hex
    env = demo_env(args, token)
    cmd = ["bash", os.path.join(args.root, "scripts", "demo.sh"), "--quick", "--out", out]
    print("running:", " ".join(cmd), flush=True)
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                           timeout=args.timeout_s, start_new_session=True)
        rc, output = p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired as e:
        rc, output = "timeout", (e.stdout or b"").decode() + (e.stderr or b"").decode()
    wall = time.monotonic() - t0
    print(output)
    check("demo.sh --quick exits 0", rc == 0, f"status {rc} after {wall:.0f} s")
    # The budget is 3 minutes; the bound leaves a minute for a machine shared with
    # builds (measured: 148 s while two other colcon builds ran).
    check("demo.sh --quick within 4 minutes (after the build)", wall <= 240.0, f"{wall:.0f} s")
    stages = re.findall(r"^\[demo +[0-9.]+s\] (\d+)/13 (\w+):", output, re.M)
    check("one progress line per stage (13)", len(stages) == 13, f"{[s[1] for s in stages]}")
    check("no stage failed", "FAILED at stage" not in output)

    # Orphans: the demo stops everything it started (a short grace for the last exits).
    left = token_processes(token)
    for _ in range(20):
        if not left:
            break
        time.sleep(0.25)
        left = token_processes(token)
    check("no process of the demo left running", not left, f"{left}")
    for pid, _ in left:  # the test's own clean-up: only processes carrying its token
        try:
            os.kill(pid, 9)
        except OSError:
            pass

    md_path = os.path.join(out, "report.md")
    html_path = os.path.join(out, "report.html")
    if not check("report.md and report.html written", os.path.exists(md_path) and
                 os.path.exists(html_path)):
        return finish(out, args.keep)
    md = open(md_path).read()

    # Tables with numbers.
    t1 = table_rows(md, "| condition | +x")
    check("Table 1 has numeric rows", len(t1) >= 3 and all(first_float(r[-2]) is not None
                                                          for r in t1), f"{len(t1)} rows")
    t2 = table_rows(md, "| condition | DVPF deviation")
    check("Table 2 has numeric rows", t2 and all(first_float(r[1]) is not None for r in t2),
          f"{len(t2)} rows")
    cl = {r[0]: r for r in table_rows(md, "| flight | time flown s")}
    check("the closed-loop table has the expert, DVPF, vanilla and hover rows",
          "expert_1" in cl and "dvpf" in cl and "vanilla" in cl and
          any(k.startswith("hover") for k in cl), f"{list(cl)}")
    if "expert_1" in cl:
        e = cl["expert_1"]
        check("the expert flew its circle over DDS (>= 4 m travelled, >= 80 % progress, "
              ">= 0.9 laps on the circle)",
              first_float(e[3]) >= 4.0 and first_float(e[6]) >= 80.0 and first_float(e[8]) >= 0.9,
              f"{e[3]} m, {e[6]}, {e[8]} laps")
    for name in ("dvpf", "vanilla"):
        if name in cl:
            r = cl[name]
            check(f"the {name} flight flew over DDS (>= 5 s, >= 300 poses, the vehicle moved)",
                  first_float(r[1]) >= 5.0 and first_float(r[2]) >= 300 and first_float(r[3]) > 0.05,
                  f"{r[1]} s, {r[2]} poses, {r[3]} m travelled, progress {r[6]}")
    lat = re.search(r"median (\d+) us, p90 \d+ us, p99 (\d+) us", md)
    check("pose -> command latency reported", lat is not None)
    off = table_rows(md, "| policy | deviation | max accel | progress")
    check("offline rollouts of the policy learned over DDS have numbers",
          len(off) == 2 and all(first_float(r[1]) is not None for r in off))
    # The bag of the run (issue 13): dvpf_bag recorded the flights and the report shows its info.
    counts = {t: int(c) for t, c in re.findall(r"Topic: (\S+) \| Type: \S+ \| Count: (\d+)", md)}
    check("the report's bag section lists the run's recorded poses and commands",
          counts.get("dvpf/vehicle/pose", 0) >= 1000 and counts.get("dvpf/vehicle/cmd_vel", 0) >= 100
          and counts.get("dvpf/model/policy_field", 0) >= 1,
          f"{counts}")
    check("the run section names vendor, seed, cores and the stage times",
          "| DDS vendor(s) | cyclonedds" in md and "| seed | 1 |" in md and "cores" in md and
          len(table_rows(md, "| stage | wall time s")) == 13)

    # Figures.
    figs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    check("the report has Figure 4, the DDS flights and the offline rollouts",
          {"figures/figure4.png", "figures/dds_flights.png",
           "figures/dds_policy_offline.png"} <= set(figs), f"{figs}")
    for fig in figs:
        path = os.path.join(out, fig)
        size = png_size(path) if os.path.exists(path) else None
        check(f"{fig} is a non-empty PNG", size and size[0] >= 400 and size[1] >= 300 and
              os.path.getsize(path) > 10000, f"{size}, {os.path.getsize(path) if size else 0} B")

    # The page in a real browser.
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if check("chromium is installed (./dvpf deps installs it)", chromium is not None):
        udd = tempfile.mkdtemp(prefix="dvpf_chromium_")
        flags = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", f"--user-data-dir={udd}",
                 "--virtual-time-budget=10000"]
        url = "file://" + html_path
        dom = subprocess.run(flags + ["--dump-dom", url], capture_output=True, text=True,
                             timeout=120).stdout
        m = re.search(r'data-images="(\d+)/(\d+)"', dom)
        check("report.html: every image decoded in Chromium",
              m is not None and m.group(1) == m.group(2) and int(m.group(2)) == len(figs),
              m.group(0) if m else "no data-images attribute after load")
        shot = os.path.join(out, "report_screenshot.png")
        subprocess.run(flags + ["--window-size=1300,2400", f"--screenshot={shot}", url],
                       capture_output=True, text=True, timeout=120)
        ok = os.path.exists(shot) and os.path.getsize(shot) > 20000
        if ok:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.image as mpimg
            img = mpimg.imread(shot)
            ok = float(img[..., :3].std()) > 0.02
        check("report.html screenshot is not blank", ok)
        shutil.rmtree(udd, ignore_errors=True)
    return finish(out, args.keep)


def demo_env(args, token):
    env = dict(os.environ)
    env.pop("DVPF_DEMO_LEASED", None)
    env.pop("DVPF_DOMAIN_ID", None)
    env["DVPF_DEMO_RUN_ID"] = token
    env["PATH"] = os.pathsep.join([d for d in args.path_dir if d] + [env.get("PATH", "")])
    return env


def interrupt(args):
    """Ctrl-C a few seconds into a stage: a clean stop, no process left."""
    import signal
    out = tempfile.mkdtemp(prefix="dvpf_demo_int_")
    token = "int-" + uuid.uuid4().hex
    log = open(os.path.join(out, "demo.log"), "w+")
    p = subprocess.Popen(["bash", os.path.join(args.root, "scripts", "demo.sh"), "--quick",
                          "--out", out], env=demo_env(args, token), stdin=subprocess.DEVNULL,
                         stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.monotonic() + 180
    pattern = re.compile(r"^\[demo +[0-9.]+s\] \d+/13 " + re.escape(args.interrupt_in) + ":", re.M)
    seen = False
    while time.monotonic() < deadline and p.poll() is None:
        log.seek(0)
        if pattern.search(log.read()):
            seen = True
            break
        time.sleep(0.2)
    check(f"the demo reached stage {args.interrupt_in}", seen)
    time.sleep(4.0)  # into the stage: nodes, recorders and a flight running
    running = token_processes(token)
    check("processes of the demo were running before Ctrl-C", len(running) >= 3,
          f"{len(running)} processes")
    t0 = time.monotonic()
    os.killpg(p.pid, signal.SIGINT)
    try:
        rc = p.wait(timeout=30)
    except subprocess.TimeoutExpired:
        rc = "timeout"
    took = time.monotonic() - t0
    log.seek(0)
    text = log.read()
    print(text)
    check("the demo exits 130 within 30 s of Ctrl-C", rc == 130, f"status {rc} after {took:.1f} s")
    check("it names the interrupted stage", f'during stage "{args.interrupt_in}"' in text)
    left = token_processes(token)
    for _ in range(20):
        if not left:
            break
        time.sleep(0.25)
        left = token_processes(token)
    check("no process of the demo left running after Ctrl-C", not left, f"{left}")
    for pid, _ in left:
        try:
            os.kill(pid, 9)
        except OSError:
            pass
    return finish(out, args.keep)


def fail_at(args):
    """A stage that fails: exit 1, the stage and the reason named, no process left."""
    out = tempfile.mkdtemp(prefix="dvpf_demo_fail_")
    token = "fail-" + uuid.uuid4().hex
    env = demo_env(args, token)
    env["DVPF_DEMO_FAIL_AT"] = args.fail_at
    p = subprocess.run(["bash", os.path.join(args.root, "scripts", "demo.sh"), "--quick", "--out",
                        out], env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                       timeout=180, start_new_session=True)
    text = p.stdout + p.stderr
    print(text)
    check("the demo exits 1", p.returncode == 1, f"status {p.returncode}")
    check("it names the stage and the reason",
          f'FAILED at stage "{args.fail_at}": injected failure' in text)
    check("the stage is marked failed in stages.tsv",
          f"\t{args.fail_at}\t" in open(os.path.join(out, "stages.tsv")).read() and
          "failed" in open(os.path.join(out, "stages.tsv")).read())
    left = token_processes(token)
    for _ in range(20):
        if not left:
            break
        time.sleep(0.25)
        left = token_processes(token)
    check("no process of the demo left running after the failure", not left, f"{left}")
    for pid, _ in left:
        try:
            os.kill(pid, 9)
        except OSError:
            pass
    return finish(out, args.keep)


def finish(out, keep):
    passed = sum(1 for _, ok in CHECKS if ok)
    failed = len(CHECKS) - passed
    if keep or failed:
        print(f"output kept in {out}")
    else:
        shutil.rmtree(out, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
