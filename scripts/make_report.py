#!/usr/bin/env python3
"""Writes OUT/report.md from the metrics JSON files the demo produced (standard library only)."""
import argparse
import csv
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
    ("sim_whole_clean", "Simulated whole flights, clean"),
    ("sim_whole_push", "Simulated whole flights, steady push"),
    ("sim_whole_gain", "Simulated whole flights, gain error"),
    ("sim_whole_drag_asymmetry", "Simulated whole flights, asymmetric drag"),
    ("sim_whole_learnable", "Simulated whole flights, all learnable errors"),
    ("sim_whole_noise", "Simulated whole flights, zero-mean noise"),
    ("sim_whole_lag", "Simulated whole flights, command lag"),
    ("real_no_fans", "Real quadrotor, no fans"),
    ("real_heldout_T4", "Real quadrotor, T0..T3 -> T4"),
]
MODELS = ["learned", "nominal", "linear"]
TABLE2_ROWS = [
    ("sim_circles", "Simulated circles"),
    ("real_no_fans", "Real quadrotor, no fans"),
    ("real_no_fans_cruise", "Real quadrotor, no fans, cruise phase"),
]


def score_cells(score):
    return [fmt(score.get(k)) for k in
            ("cosine_all", "cosine_moving", "velocity_rmse_mps", "velocity_rmse_relative",
             "log_likelihood", "tracking_error_m")]


def table1_baselines(out):
    """Table 1 beside the nominal and linear baselines, on training and held-out flights."""
    lines = ["", "### Beside the baselines a sceptic would try", "",
             "Every model scored on the same steps: the learned kernels (the paper's model, and "
             "the speed-scaled variant `training.speed_scaled: true`), the nominal model (each "
             "action moves along its axis at the commanded speed, no learning) and a "
             "least-squares linear velocity map fitted to the training steps. cos: Table 1 "
             "`all` over every step / over moving steps (commanded speed >= 0.2 m/s); RMSE of "
             "the expected against the executed velocity (m/s, and relative to the RMS speed); "
             "log-lik: mean log-likelihood of the next observed state's memberships under the "
             "predicted belief (floor 1e-4 per cell); track: the filter's mean error (m) at "
             "withheld observations (every 4th dropped). Held-out rows score flights the model "
             "was not trained on.", "",
             "| condition | data | model | cos all | cos moving | RMSE m/s | RMSE rel | log-lik "
             "| track m | steps |", "|---|---|---|---|---|---|---|---|---|---|"]
    warned = []
    for key, name in TABLE1_ROWS:
        for suffix, variant in (("", "paper"), (".scaled", "speed-scaled")):
            m = load(os.path.join(out, "table1", key + suffix + ".json"))
            if m is None or "train" not in m:
                continue
            if not m.get("commanded_actions", True) and name not in warned:
                warned.append(name)
            for part, label in (("train", "training"), ("eval", "held out")):
                if part not in m:
                    continue
                c = m[part]
                for model in MODELS:
                    if model != "learned" and suffix:
                        continue  # the baselines do not depend on the variant
                    shown = f"learned ({variant})" if model == "learned" else model
                    lines.append(f"| {name} | {label} | {shown} | " +
                                 " | ".join(score_cells(c[model])) + f" | {c.get('samples', '?')} |")
    if warned:
        lines += ["", "**Warning:** " + ", ".join(warned) + ": the demonstrations carry no "
                  "commanded velocity, so the action is the executed velocity and the expected "
                  "velocity points along it by construction. The cosine there is not evidence "
                  "of learning (the nominal model scores as high or higher)."]
    return lines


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


COLOURS = {"demonstration": "#222222", "dvpf": "#1f77b4", "vanilla": "#d62728"}


def load_rollouts(path):
    """{(policy, demo, seed): [(x, y, z), ...]} from a `dvpf_learn evaluate --rollouts-csv`."""
    tracks = {}
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                key = (row["policy"], int(row["demo"]), int(row["seed"]))
                tracks.setdefault(key, []).append(
                    (float(row["x"]), float(row["y"]), float(row["z"])))
    except FileNotFoundError:
        return None
    except (KeyError, ValueError) as e:
        sys.exit(f"make_report: {path}: malformed rollouts CSV: {e}")
    return tracks


def polyline(points, colour, width, opacity):
    pts = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
    return (f'<polyline points="{pts}" fill="none" stroke="{colour}" '
            f'stroke-width="{width}" stroke-opacity="{opacity}"/>')


def write_rollout_figure(tracks, title, path):
    """Top view (x, y) and altitude over time of every demonstration and of the first rollout
    (seed 0) of each policy from each demonstration's start, as a standalone SVG."""
    shown = {k: v for k, v in tracks.items() if k[2] == 0}
    xs = [p[0] for t in shown.values() for p in t]
    ys = [p[1] for t in shown.values() for p in t]
    zs = [p[2] for t in shown.values() for p in t]
    if not xs:
        return False
    size, pad = 360, 30
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1e-6)
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2

    def top(p):
        return (pad + (p[0] - cx) / span * size + size / 2,
                pad + size / 2 - (p[1] - cy) / span * size)

    longest = max(len(t) for t in shown.values())
    z_max = max(max(zs), 1e-6)
    w2, x2 = 420, 2 * pad + size + 20

    def side(i, p):
        return (x2 + i / max(longest - 1, 1) * w2, pad + size - p[2] / z_max * size)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{x2 + w2 + pad}" '
           f'height="{size + 2 * pad + 30}" font-family="sans-serif" font-size="12">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{pad}" y="18">{title}: top view (x, y)</text>',
           f'<text x="{x2}" y="18">altitude z over steps (0 .. {z_max:.2f} m)</text>',
           f'<rect x="{pad}" y="{pad}" width="{size}" height="{size}" fill="none" stroke="#ccc"/>',
           f'<rect x="{x2}" y="{pad}" width="{w2}" height="{size}" fill="none" stroke="#ccc"/>']
    for policy, width, opacity in (("demonstration", 2.5, 0.35), ("vanilla", 1.2, 0.8),
                                   ("dvpf", 1.2, 0.9)):
        for (p, _, _), t in sorted(shown.items()):
            if p != policy:
                continue
            out.append(polyline([top(q) for q in t], COLOURS[p], width, opacity))
            out.append(polyline([side(i, q) for i, q in enumerate(t)], COLOURS[p], width, opacity))
    legend_y = size + 2 * pad + 15
    for i, (name, colour) in enumerate(COLOURS.items()):
        out.append(f'<rect x="{pad + i * 150}" y="{legend_y - 9}" width="14" height="4" '
                   f'fill="{colour}"/><text x="{pad + i * 150 + 20}" y="{legend_y}">{name}</text>')
    out.append(f'<text x="{x2}" y="{legend_y}">seed 0 of every start; '
               f'{span:.2f} m across the top view</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return True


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
    lines += table1_baselines(args.out)

    lines += ["", "## Table 2: reconstructing demonstrations", "",
              "Trajectory deviation (mean distance of rollout points to the demonstrated path) "
              "and maximum acceleration, both normalised by the lattice diagonal.", "",
              "| condition | DVPF deviation | DVPF max accel | vanilla deviation | "
              "vanilla max accel | rollouts | coverage DVPF / vanilla |",
              "|---|---|---|---|---|---|---|"]
    have_table2 = False
    for key, name in TABLE2_ROWS:
        m = load(os.path.join(args.out, "table2", key + ".json"))
        if m is None:
            continue
        have_table2 = True
        d, v = m["table2"]["dvpf"], m["table2"]["vanilla"]
        cov = m.get("coverage")
        cov_text = "–" if cov is None else f"{fmt(cov['dvpf'])} / {fmt(cov['vanilla'])}"
        lines.append(f"| {name} | **{fmt(d['deviation'])}** | {fmt(d['max_accel'])} | "
                     f"{fmt(v['deviation'])} | {fmt(v['max_accel'])} | {m.get('rollouts', '?')} | "
                     f"{cov_text} |")
    if not have_table2:
        lines.append("| (Table 2 not run in this build) | | | | | | |")
    lines += ["", "Metrics that a stalled or backwards rollout cannot pass (`dvpf_learn evaluate` "
              "JSON `metrics`): progress = share of the demonstrated path's arc length flown along "
              "it in order; symmetric deviation = mean of rollout -> path and path -> rollout, / "
              "lattice diagonal; stuck = share of 2 s windows with net displacement < 0.3 m; "
              "take-off / landing = share of rollouts that reproduce them (– : the demonstrations "
              "have none). Target (issue 11): progress >= 90 % with symmetric deviation <= 0.03.",
              "", "| condition | policy | progress | sym. deviation | stuck | take-off | landing | "
              "max accel |", "|---|---|---|---|---|---|---|---|"]

    def pct(v):
        return "–" if v is None else f"{100.0 * v:.0f} %"

    for key, name in TABLE2_ROWS:
        m = load(os.path.join(args.out, "table2", key + ".json"))
        if m is None or "metrics" not in m:
            continue
        ref = m["metrics"].get("demonstrations", [])
        if ref:
            stuck = sum(r["stuck_fraction"] for r in ref) / len(ref)
            lines.append(f"| {name} | demonstrations | 100 % | 0 | {pct(stuck)} | – | – | – |")
        for policy in ("dvpf", "vanilla"):
            p = m["metrics"][policy]
            lines.append(f"| {name} | {policy} | {pct(p['progress'])} | "
                         f"{fmt(p['symmetric_deviation'])} | {pct(p['stuck_fraction'])} | "
                         f"{pct(p['takeoff'])} | {pct(p['landing'])} | {fmt(p['max_accel'])} |")
    figures = []
    for key, name in TABLE2_ROWS:
        tracks = load_rollouts(os.path.join(args.out, "table2", key + ".rollouts.csv"))
        if tracks and write_rollout_figure(tracks, name,
                                           os.path.join(args.out, "table2", key + ".svg")):
            figures.append(f"![{name}: demonstrations and rollouts](table2/{key}.svg)")
    if figures:
        lines += ["", "Rollouts (black: demonstrations; blue: DVPF; red: vanilla; the first "
                  "rollout from each demonstration's start):", ""] + figures
    lines += ["", "Deviation: mean distance from each rollout point to the demonstrated path "
              "(the issue's definition; it rewards a policy that stalls on the path). Coverage: "
              "mean distance from each demonstrated point to the rollout (small only when the "
              "rollout flies the whole path). Rewards learned with the `dvpf_learn reward` "
              "defaults (plain SGD, gamma 0.9, moving steps only: net speed >= 0.2 m/s over 1 s, "
              "z >= 0.3 m); the cruise row also keeps only steps within 0.15 m of each flight's "
              "highest z.", "",
              "The paper (real quadrotor, no fans): DVPF deviation 0.0440, max accel 0.0319; "
              "vanilla 0.2375, 0.1828.", ""]

    lines += ["## Files", "",
              "- `dataset/`: the simulated demonstrations, worlds and manifest",
              "- `table1/*.dvpf`, `table1/*.json`: learned transition models and their metrics",
              "- `table2/*.json`: rollout metrics (the ~60 MB policy files are deleted)",
              "- `table2/*.rollouts.csv`, `table2/*.svg`: every rollout and the demonstrated "
              "paths, and the figures above", ""]
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
