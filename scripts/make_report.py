#!/usr/bin/env python3
"""Writes OUT/report.md from the metrics JSON files the demo produced (standard library only)."""
import argparse
import datetime
import json
import os
import sys

ACTIONS = ["+x", "-x", "+y", "-y", "+z", "-z", "+yaw", "-yaw"]
PAPER_TABLE1 = {  # +x -x +y -y +z -z, all (the paper reports no yaw columns)
    "Simulated, no noise": [0.9322, 0.9243, 0.9073, 0.8918, 0.9057, 0.9440, 0.9174],
    "Simulated, artificial noise": [0.8917, 0.8327, 0.8465, 0.8809, 0.8427, 0.9251, 0.8699],
    "Real quadrotor, no fans": [0.9272, 0.9350, 0.9693, 0.9612, 0.7977, 0.9734, 0.9273],
    "Real quadrotor, with fans": [0.9083, 0.9225, 0.9822, 0.9787, 0.7103, 0.9152, 0.9029],
}
TABLE1_ROWS = [
    ("sim_no_noise", "Simulated, no noise"),
    ("sim_control_noise", "Simulated, control noise"),
    ("sim_fans", "Simulated, fans"),
    ("real_no_fans", "Real quadrotor, no fans"),
]
TABLE2_ROWS = [
    ("sim_circles", "Simulated circles"),
    ("real_no_fans", "Real quadrotor, no fans"),
]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as e:
        sys.exit(f"make_report: {path}: malformed JSON: {e}")


def fmt(v):
    return "–" if v is None else f"{v:.4f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", default="1")
    ap.add_argument("--seconds", default="?")
    args = ap.parse_args()

    lines = ["# DVPF demo report", ""]
    lines += [
        f"Generated {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')} by `./dvpf demo` "
        f"(dataset seed {args.seed}, {args.seconds} s end to end).", "",
        "Everything below was computed by this run; the paper's numbers are quoted for "
        "comparison only.", ""]

    lines += ["## Table 1: learned transition dynamics", "",
              "Cosine similarity between the expected velocity under the learned kernels, "
              "q_t = sum_k offset_k sum_j beta_j T_j(k) cell/dt, and the executed velocity "
              "(x, y, z), per dominant action and across all samples.", "",
              "| condition | " + " | ".join(ACTIONS) + " | all | samples |",
              "|---|" + "---|" * (len(ACTIONS) + 2)]
    have_table1 = False
    for key, name in TABLE1_ROWS:
        m = load(os.path.join(args.out, "table1", key + ".json"))
        if m is None:
            continue
        have_table1 = True
        t = m["table1"]
        lines.append(f"| {name} | " + " | ".join(fmt(t.get(a)) for a in ACTIONS) +
                     f" | **{fmt(t.get('all'))}** | {m.get('samples', '?')} |")
    if not have_table1:
        lines.append("| (no Table 1 results) |" + " |" * (len(ACTIONS) + 2))
    lines += ["", "The paper (Table 1; +x -x +y -y +z -z, all):", ""]
    for name, v in PAPER_TABLE1.items():
        lines.append(f"- {name}: " + ", ".join(f"{x:.4f}" for x in v[:-1]) + f"; all {v[-1]:.4f}")

    lines += ["", "## Table 2: reconstructing demonstrations", "",
              "Trajectory deviation (mean distance of rollout points to the demonstrated path) "
              "and maximum acceleration, both normalised by the lattice diagonal.", "",
              "| condition | DVPF deviation | DVPF max accel | vanilla deviation | "
              "vanilla max accel | rollouts | symmetric deviation DVPF / vanilla |",
              "|---|---|---|---|---|---|---|"]
    have_table2 = False
    for key, name in TABLE2_ROWS:
        m = load(os.path.join(args.out, "table2", key + ".json"))
        if m is None:
            continue
        have_table2 = True
        d, v = m["table2"]["dvpf"], m["table2"]["vanilla"]
        sym = load(os.path.join(args.out, "table2", key + ".symmetric.json"))
        sym_text = "–" if sym is None else (fmt(sym["table2"]["dvpf"]["deviation"]) + " / " +
                                            fmt(sym["table2"]["vanilla"]["deviation"]))
        lines.append(f"| {name} | **{fmt(d['deviation'])}** | {fmt(d['max_accel'])} | "
                     f"{fmt(v['deviation'])} | {fmt(v['max_accel'])} | {m.get('rollouts', '?')} | "
                     f"{sym_text} |")
    if not have_table2:
        lines.append("| (Table 2 not run in this build) | | | | | | |")
    lines += ["", "Deviation: mean distance from each rollout point to the demonstrated path "
              "(the issue's definition; it rewards a policy that stalls on the path). Symmetric: "
              "the mean of that and of the distance from each demonstrated point to the rollout, "
              "so the whole path must be covered. Real flights: reward learned with plain SGD on "
              "cruise steps (see README, Known gaps).", "",
              "The paper (real quadrotor, no fans): DVPF deviation 0.0440, max accel 0.0319; "
              "vanilla 0.2375, 0.1828.", ""]

    lines += ["## Files", "",
              "- `dataset/`: the simulated demonstrations, worlds and manifest",
              "- `table1/*.dvpf`, `table1/*.json`: learned transition models and their metrics",
              "- `table2/*.json`: rollout metrics (the ~60 MB policy files are deleted)", ""]
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
