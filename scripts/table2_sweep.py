#!/usr/bin/env python3
"""Robustness sweep of Table 2 (issue 11): one set of reward defaults, many training sets.

Runs (each: transition kernels and rewards learned on the run's training flights only, then
`dvpf_learn evaluate` on the training flights and on the flights left out):
  real   every single shared real flight, every pair, and leave-one-out (5 + 10 + 5 runs);
         evaluated on all five flights (training and held-out columns)
  sim    simulated circle sets from dataset seeds (horizontal: circles 0, 2, 4; vertical:
         circle 6; fans: horizontal circles 1, 3 with fans; of each set the flights of its
         majority direction: a stationary policy cannot fly a circle both ways), evaluated on
         their training flights

Which runs choose defaults and which are reported (never tune on the reported ones):
  --subset tune    sim seeds 1-3 and the real runs T0, T2, T0+T2
  --subset report  everything else (sim seeds 4..; 17 real runs)
  --subset all     both

A run passes when DVPF, on its training flights, flies >= 90 % of the demonstrated arc length
with symmetric deviation <= 0.03, and beats vanilla on symmetric deviation and max
acceleration. Prints a Markdown table (runs x metrics) and writes DIR/sweep.json.

Needs dvpf_learn and dvpf_sim on PATH (source install/setup.bash). Long: about 15 s per run
on a 2-core machine; run with nice. Extra reward flags: --reward-args "--gamma 0.95".
"""
import argparse
import itertools
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REAL_DEFAULT = os.path.join(ROOT, "..", "shared", "data", "real_flights")
FLIGHTS = [f"T{i}" for i in range(5)]
TUNE_REAL = [("T0",), ("T2",), ("T0", "T2")]
TUNE_SIM_SEEDS = {1, 2, 3}
# Dataset circle indices (dvpf_sim dataset: 0-4 horizontal, 5-9 vertical, odd ones with fans).
# Vertical circles each have their own random plane and centre: two of them cross, which one
# stationary policy cannot fly both ways, so the vertical set is one flight.
SIM_SETS = {
    "horizontal": [0, 2, 4],
    "vertical": [6],
    "fans": [1, 3],
}
TARGET_PROGRESS = 0.9
TARGET_SYMMETRIC = 0.03


def run(cmd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(shlex.quote(c) for c in cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"table2_sweep: command failed ({r.returncode}), see {log}: {' '.join(cmd)}")


def circle_direction(path):
    """+1 counter-clockwise, -1 clockwise (about the mean of the path, in its main plane)."""
    pts = []
    with open(path) as f:
        header = f.readline().strip().split(",")
        ix, iy, iz = header.index("x"), header.index("y"), header.index("z")
        for line in f:
            c = line.split(",")
            pts.append((float(c[ix]), float(c[iy]), float(c[iz])))
    n = len(pts)
    mean = [sum(p[k] for p in pts) / n for k in range(3)]
    # Angular momentum about the mean; the dominant component gives the plane and the sign.
    L = [0.0, 0.0, 0.0]
    for a, b in zip(pts, pts[1:]):
        r = [a[k] - mean[k] for k in range(3)]
        d = [b[k] - a[k] for k in range(3)]
        L[0] += r[1] * d[2] - r[2] * d[1]
        L[1] += r[2] * d[0] - r[0] * d[2]
        L[2] += r[0] * d[1] - r[1] * d[0]
    k = max(range(3), key=lambda i: abs(L[i]))
    return 1 if L[k] > 0 else -1


def evaluate_run(name, train, evaluate, work, reward_args, log, keep):
    """Learns on `train`, evaluates on `evaluate` (train first); returns the evaluate JSON."""
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    model, policy = os.path.join(d, "t.dvpf"), os.path.join(d, "p.policy")
    t0 = time.time()
    run(["dvpf_learn", "transition", "--demos", *train, "--out", model,
         "--json", os.path.join(d, "t.json"), "--log-level", "warn"], log)
    run(["dvpf_learn", "reward", "--demos", *train, "--transition", model, "--out", policy,
         "--json", os.path.join(d, "r.json"), "--log-level", "warn", *reward_args], log)
    cmd = ["dvpf_learn", "evaluate", "--policy", policy, "--demos", *evaluate,
           "--json", os.path.join(d, "e.json"), "--log-level", "warn"]
    if keep:
        cmd += ["--rollouts-csv", os.path.join(d, "rollouts.csv")]
    run(cmd, log)
    os.remove(policy)  # ~60 MB
    with open(os.path.join(d, "e.json")) as f:
        e = json.load(f)
    e["seconds"] = time.time() - t0
    return e


def summarise(e, n_train):
    """Means of the per-demo metrics over the training flights and over the held-out ones."""
    out = {}
    for policy in ("dvpf", "vanilla"):
        per = e["metrics"][policy]["per_demo"]
        for part, rows in (("train", per[:n_train]), ("held_out", per[n_train:])):
            if not rows:
                continue
            out[f"{policy}_{part}"] = {
                k: sum(r[k] for r in rows) / len(rows)
                for k in ("progress", "symmetric_deviation", "stuck_fraction", "max_accel",
                          "to_path_deviation")
            }
    return out


def passes(s):
    d, v = s["dvpf_train"], s["vanilla_train"]
    return (d["progress"] >= TARGET_PROGRESS and d["symmetric_deviation"] <= TARGET_SYMMETRIC
            and d["symmetric_deviation"] < v["symmetric_deviation"]
            and d["max_accel"] < v["max_accel"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="work directory (models, metrics, logs)")
    ap.add_argument("--subset", choices=["tune", "report", "all"], default="report")
    ap.add_argument("--kinds", default="real,sim", help="real, sim or both (default)")
    ap.add_argument("--sim-seeds", default="1,2,3,4,5,6,7,8",
                    help="dataset seeds (default 1-8: 1-3 tune, 4-8 report)")
    ap.add_argument("--reward-args", default="", help="extra dvpf_learn reward flags")
    ap.add_argument("--real-dir", default=os.environ.get("DVPF_REAL_FLIGHTS_DIR", REAL_DEFAULT))
    ap.add_argument("--keep-rollouts", action="store_true", help="write rollouts CSV per run")
    ap.add_argument("--max-runs", type=int, default=0, help="stop after N runs (0: all)")
    args = ap.parse_args()
    for tool in ("dvpf_learn", "dvpf_sim"):
        if shutil.which(tool) is None:
            sys.exit(f"table2_sweep: {tool} not on PATH (source install/setup.bash)")
    os.makedirs(args.out, exist_ok=True)
    log = os.path.join(args.out, "sweep.log")
    reward_args = shlex.split(args.reward_args)
    kinds = set(args.kinds.split(","))
    want = lambda tune: args.subset == "all" or (args.subset == "tune") == tune  # noqa: E731

    runs = []  # (name, kind, tune, train files, evaluate files)
    if "real" in kinds:
        if not os.path.isdir(args.real_dir):
            print(f"table2_sweep: real flights not found at {args.real_dir}; skipping them",
                  file=sys.stderr)
        else:
            path = lambda t: os.path.join(args.real_dir, f"circle_{t}.csv")  # noqa: E731
            sets = [(t,) for t in FLIGHTS] + list(itertools.combinations(FLIGHTS, 2)) + \
                [tuple(x for x in FLIGHTS if x != t) for t in FLIGHTS]
            for s in sets:
                tune = s in TUNE_REAL
                if not want(tune):
                    continue
                held = [t for t in FLIGHTS if t not in s]
                name = "real " + "+".join(s) if len(s) < 4 else "real all-" + held[0]
                runs.append((name, "real", tune, [path(t) for t in s],
                             [path(t) for t in list(s) + held]))
    if "sim" in kinds:
        for seed in [int(x) for x in args.sim_seeds.split(",") if x]:
            tune = seed in TUNE_SIM_SEEDS
            if not want(tune):
                continue
            ds = os.path.join(args.out, f"dataset_{seed}")
            if not os.path.exists(os.path.join(ds, "manifest.yaml")):
                params = os.path.join(args.out, "circles_only.yaml")
                with open(params, "w") as f:
                    f.write("dataset:\n  goal_demos: 0\n")
                run(["dvpf_sim", "dataset", "--seed", str(seed), "--out", ds, "--params", params,
                     "--log-level", "warn"], log)
            for set_name, idx in SIM_SETS.items():
                files = [os.path.join(ds, "demos", f"circle_{i:03d}.csv") for i in idx]
                files = [f for f in files if os.path.exists(f)]
                dirs = {f: circle_direction(f) for f in files}
                major = max((1, -1), key=lambda s: sum(1 for f in files if dirs[f] == s))
                files = [f for f in files if dirs[f] == major]
                label = f"sim s{seed} {set_name} ({len(files)} {'ccw' if major > 0 else 'cw'})"
                runs.append((label, "sim", tune, files, files))
    if args.max_runs > 0:
        runs = runs[:args.max_runs]

    results = []
    for i, (name, kind, tune, train, evaluate) in enumerate(runs):
        print(f"[sweep] {i + 1}/{len(runs)} {name}", file=sys.stderr, flush=True)
        work = name.replace(" ", "_").replace("+", "_").replace("(", "").replace(")", "")
        e = evaluate_run(work, train, evaluate, args.out, reward_args, log, args.keep_rollouts)
        s = summarise(e, len(train))
        results.append({"run": name, "kind": kind, "tune": tune, "train": len(train),
                        "seconds": e["seconds"], **s, "pass": passes(s)})

    def f(v, pct=False):
        if v is None:
            return "–"
        return f"{100 * v:.0f} %" if pct else f"{v:.4f}"

    lines = ["| run | set | DVPF progress | DVPF sym. dev | DVPF stuck | DVPF max acc | "
             "vanilla progress | vanilla sym. dev | vanilla max acc | held-out DVPF progress / "
             "sym. dev | pass |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        d, v, h = r["dvpf_train"], r["vanilla_train"], r.get("dvpf_held_out")
        held = "–" if h is None else f"{f(h['progress'], True)} / {f(h['symmetric_deviation'])}"
        lines.append(
            f"| {r['run']} | {'tune' if r['tune'] else 'report'} | {f(d['progress'], True)} | "
            f"{f(d['symmetric_deviation'])} | {f(d['stuck_fraction'], True)} | "
            f"{f(d['max_accel'])} | {f(v['progress'], True)} | {f(v['symmetric_deviation'])} | "
            f"{f(v['max_accel'])} | {held} | {'yes' if r['pass'] else 'no'} |")
    n = len(results)
    ok = sum(1 for r in results if r["pass"])
    beats = sum(1 for r in results
                if r["dvpf_train"]["symmetric_deviation"] < r["vanilla_train"]["symmetric_deviation"]
                and r["dvpf_train"]["max_accel"] < r["vanilla_train"]["max_accel"])
    target = sum(1 for r in results if r["dvpf_train"]["progress"] >= TARGET_PROGRESS
                 and r["dvpf_train"]["symmetric_deviation"] <= TARGET_SYMMETRIC)
    summary = (f"{n} runs ({args.subset}): {target} meet progress >= 90 % with symmetric "
               f"deviation <= 0.03 ({100 * target / max(n, 1):.0f} %, target >= 90 %); DVPF "
               f"beats vanilla on both in {beats}; {ok} pass all")
    lines += ["", summary]
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out, "sweep.md"), "w") as fo:
        fo.write(text + "\n")
    with open(os.path.join(args.out, "sweep.json"), "w") as fo:
        json.dump({"subset": args.subset, "reward_args": args.reward_args, "runs": results}, fo,
                  indent=1)
    return 0 if n > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
