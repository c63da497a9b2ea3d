#!/usr/bin/env python3
"""Writes OUT/report.md and a self-contained OUT/report.html (figures inline as base64 PNG)
from what scripts/demo.sh produced: the DDS run (OUT/dds: flights recorded from DDS, the
learner service's replies, the learned policy's HDF5 export), the offline tables (OUT/table1,
OUT/table2) and the stage times (OUT/stages.tsv, OUT/run_info.tsv).

Figures: matplotlib (scripts/report_figures.py), into OUT/figures/*.png. Run with
/usr/bin/python3 (Debian's python3-matplotlib, python3-h5py, python3-numpy).
"""
import argparse
import base64
import datetime
import html
import json
import os
import platform
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_metrics as fm  # noqa: E402
import numpy as np  # noqa: E402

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
    lines = ["", "#### Beside the baselines a sceptic would try", "",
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




def offline_tables(args, figdir):
    lines = []
    lines += ["### Table 1: learned transition dynamics", "",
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

    lines += ["", "### Table 2: reconstructing demonstrations", "",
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
        png = os.path.join(figdir, f"offline_{key}.png")
        dt = (load(os.path.join(args.out, "table2", key + ".train.json")) or {}).get("dt_s", 0.0625)
        if reuse(png) or rf().rollouts_figure(os.path.join(args.out, "table2", key + ".rollouts.csv"),
                                               name, png, dt):
            figures.append(f"![{name}: demonstrations and offline rollouts (black: demonstrations; "
                           f"blue: DVPF; red: vanilla)](figures/offline_{key}.png)")
    if figures:
        lines += ["", "Rollouts (seed 0 from each demonstration's start):", ""] + figures
    lines += ["", "Deviation: mean distance from each rollout point to the demonstrated path "
              "(the issue's definition; it rewards a policy that stalls on the path). Coverage: "
              "mean distance from each demonstrated point to the rollout (small only when the "
              "rollout flies the whole path). Rewards learned with the `dvpf_learn reward` "
              "defaults (plain SGD, gamma 0.9, moving steps only: net speed >= 0.2 m/s over 1 s, "
              "z >= 0.3 m); the cruise row also keeps only steps within 0.15 m of each flight's "
              "highest z.", "",
              "The paper (real quadrotor, no fans): DVPF deviation 0.0440, max accel 0.0319; "
              "vanilla 0.2375, 0.1828.", ""]

    return lines


# ---------------------------------------------------------------- helpers
REUSE = False  # --reuse-figures: keep PNGs that exist (the second pass of demo.sh)
LAP_M = 2.0 * 3.141592653589793 * 0.8  # the demo's circle: 0.8 m radius (scripts/demo.sh)


def reuse(png):
    return REUSE and os.path.exists(png) and os.path.getsize(png) > 0


def rf():
    import report_figures  # matplotlib: imported only when a figure is drawn
    return report_figures


def read_tsv(path):
    rows = []
    if os.path.exists(path):
        with open(path) as f:
            rows = [line.rstrip("\n").split("\t") for line in f if line.strip()]
    return rows


def sh(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=20).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def deb_version(pkg):
    return sh(["dpkg-query", "-W", "-f=${Version}", pkg]) or "?"


def num(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def reply_metrics(path):
    """name: value lines of dvpf_learner_client's stdout."""
    out = {}
    if os.path.exists(path):
        for line in open(path):
            if ": " in line:
                k, v = line.strip().split(": ", 1)
                out[k] = v
    return out


def last_heartbeats(path):
    rows = fm.read_csv(path)
    nodes = {}
    for r in rows:
        n = r.get("node_name", "?")
        e = nodes.setdefault(n, {"count": 0, "detail": ""})
        e["count"] += 1
        e["detail"] = r.get("detail", "")
    return nodes


# ---------------------------------------------------------------- the DDS run
def dds_sections(args, figdir):
    d = os.path.join(args.out, "dds")
    if not os.path.isdir(d):
        return ["## The distributed run over DDS", "",
                "Not run (`scripts/demo.sh --no-dds`, or the DDS stages failed before writing "
                "anything).", ""], {}
    lines = ["## The distributed run over DDS", ""]
    info = dict(r[:2] for r in read_tsv(os.path.join(args.out, "run_info.tsv")) if len(r) >= 2)
    lines += [
        f"`dvpf_launch launch/demo_system.yaml` ran the belief tracker, perception and the "
        f"learner service ({info.get('system_dds', '?')}) for the whole run; every flight was its "
        f"own `dvpf_launch` of the vehicle link (simulator, fresh at the start pose: hovering at "
        f"the centre of the circle, 1 m up) and the planner ({info.get('flight_dds', '?')}), on "
        f"the leased DDS domain id {info.get('domain_id', '?')}. Poses, status, commands and the "
        f"belief estimate were recorded from DDS by `dvpf_topic echo`; the expert's "
        f"demonstration by the planner's demo recorder (the poses it received over DDS and the "
        f"commands it sent).", ""]
    flights = {}
    fdir = os.path.join(d, "flights")
    for name in sorted(os.listdir(fdir)) if os.path.isdir(fdir) else []:
        flights[name] = fm.load_flight(os.path.join(fdir, name))
    experts = [n for n in flights if n.startswith("expert")]
    demo = flights[experts[0]]["demo"] if experts and "demo" in flights[experts[0]] else None
    demo_xyz = demo[:, 1:4] if demo is not None else None

    # Nodes seen on the bus.
    hb = last_heartbeats(os.path.join(d, "heartbeat.csv"))
    if hb:
        lines += ["### Nodes seen on the bus (dvpf/heartbeat)", "",
                  "| node | heartbeats | last detail |", "|---|---|---|"]
        for n, e in sorted(hb.items()):
            lines.append(f"| {n} | {e['count']} | {e['detail'][:160]} |")
        lines.append("")

    # How each launch stopped (dvpf_launch: 0 when every node exited by itself on SIGINT).
    stops = []
    for label, log in [("system", os.path.join(d, "system.log"))] + [
            (n, os.path.join(fdir, n, "launch.log")) for n in flights]:
        if os.path.exists(log):
            m = re.findall(r"\[launch\] exiting with status (\d+)", open(log, errors="replace").read())
            stops.append((label, m[-1] if m else "?"))
    if stops:
        clean = all(st == "0" for _, st in stops)
        lines += [("Clean stop: " if clean else "**Not a clean stop:** ") + "dvpf_launch exit "
                  "status per launch (0: every node exited by itself on SIGINT): " +
                  ", ".join(f"{n} {st}" for n, st in stops) + ".", ""]

    # Learner service.
    lines += ["### Learning over DDS (dvpf_learner_client -> dvpf_learner_service)", ""]
    lt = reply_metrics(os.path.join(d, "learner_transition.out"))
    lr = reply_metrics(os.path.join(d, "learner_reward.out"))
    if lt or lr:
        lines += ["| request | reply metrics |", "|---|---|"]
        for label, m in (("learn transition", lt), ("learn reward", lr)):
            if m:
                shown = ", ".join(f"{k} {v}" for k, v in m.items() if k != "result")
                lines.append(f"| {label} | {shown} |")
        lines.append("")
        if demo is not None:
            lines.append(f"Trained on {len(experts)} demonstration(s) flown in this run "
                         f"({', '.join(str(len(flights[e].get('demo', []))) for e in experts)} "
                         f"rows). The planner's Table 1 is `table1_all` above; the paper's "
                         f"simulated no-noise row is 0.9174.")
            lines.append("")
    else:
        lines += ["No learner replies recorded.", ""]

    # Closed-loop metrics.
    summary = {}
    if demo_xyz is not None:
        lines += ["### Closed-loop flights (recorded from DDS)", "",
                  f"Scored against the demonstrated path of `{experts[0]}` (its {len(demo)} "
                  f"rows; arc length {fm.path_arc_length(demo_xyz):.2f} m, of which the lap is "
                  f"{LAP_M:.2f} m). Deviation: distance (m) from each flown pose to the "
                  "demonstrated path. Progress: share of the demonstrated path's arc length flown "
                  "along it, in order (a port of `core::path_progress`: a hover or a "
                  "backwards flight scores about 0). Laps on the circle: net angle swept around "
                  "the circle's centre in the demonstrated direction while within 0.3 m of the "
                  "0.8 m circle, / 2 pi. Stuck: share of 2 s windows with net "
                  "displacement < 0.3 m. Hover (do nothing) is the baseline a learned field "
                  "has to beat: the vehicle staying at its start.", "",
                  "| flight | time flown s | poses | travelled m | mean dev m | max dev m | "
                  "progress | along path m | laps on the circle | stuck | failsafe events / collisions | "
                  "rejected / saturated commands | modes | latency median / p99 us |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        order = experts + [n for n in ("dvpf", "vanilla") if n in flights]
        for name in order + ["hover"]:
            if name == "hover":
                ref = flights.get("dvpf") or (flights[experts[0]] if experts else None)
                if ref is None or "pose" not in ref:
                    continue
                track, times = fm.flight_track(ref)
                if len(track) == 0:
                    continue
                track = np.repeat(track[:1], len(track), axis=0)  # staying at the start
                st = {"failsafe_events": 0, "rejected": 0, "saturated": 0, "modes": ["(none)"],
                      "collisions": 0}
                label = "hover baseline (computed: stays at the start)"
            else:
                f = flights[name]
                track, times = fm.flight_track(f)
                st = fm.status_summary(f.get("status", []))
                label = name
            s = fm.score(track, times, demo_xyz)
            if s is None:
                lines.append(f"| {label} | (no poses) |" + " |" * 12)
                continue
            s.update(st)
            s["laps"] = fm.laps_on_circle(track, demo_xyz)
            s["max_z_m"] = float(track[:, 2].max())
            lat = flights.get(name, {}).get("latency") if name != "hover" else None
            s["latency"] = lat
            summary[name] = s
            lat_text = f"{lat['median_us']:.0f} / {lat['p99_us']:.0f}" if lat else "–"
            lines.append(
                f"| {label} | {s['time_s']:.1f} | {s['poses']} | {s['travelled_m']:.2f} | "
                f"{s['mean_dev_m']:.3f} | {s['max_dev_m']:.3f} | {100 * s['progress']:.0f} % | "
                f"{s['progress_m']:.2f} | {s['laps']:.2f} | {100 * s['stuck']:.0f} % | "
                f"{st['failsafe_events']} / {st['collisions']} | "
                f"{st['rejected']} / {st['saturated']} | {' > '.join(st['modes'])} | {lat_text} |")
        lines.append("")
        for name in ("dvpf", "vanilla"):
            s = summary.get(name)
            if not s:
                continue
            verdict = (f"flew {s['laps']:.2f} lap(s) of the demonstrated circle"
                       if s["laps"] >= 0.95 else
                       f"did **not** fly a lap: {s['laps']:.2f} of a lap on the demonstrated "
                       f"circle (net, in its direction, within 0.3 m of it)")
            verdict += (f"; {100 * s['progress']:.0f} % of the demonstrated path flown along it "
                        f"in order ({s['progress_m']:.2f} of {fm.path_arc_length(demo_xyz):.2f} m)")
            lines.append(f"- **{name}**: {verdict}; {s['travelled_m']:.2f} m travelled in "
                         f"{s['time_s']:.1f} s, mean deviation {s['mean_dev_m']:.3f} m, stuck "
                         f"{100 * s['stuck']:.0f} % of the time, {s['failsafe_events']} failsafe "
                         "event(s)" + (f"; **the vehicle link reported a collision (mode error, "
                                       f"e.g. leaving the arena)**; highest altitude "
                                       f"{s['max_z_m']:.1f} m" if s["collisions"] else "") + ".")
        h = summary.get("hover")
        if h and "dvpf" in summary:
            better = summary["dvpf"]["progress"] > h["progress"] + 0.05
            lines.append(f"- Against the hover baseline (progress {100 * h['progress']:.0f} %, "
                         f"mean deviation {h['mean_dev_m']:.3f} m): DVPF "
                         + ("makes progress along the path that hovering cannot."
                            if better else "makes **no more progress** than hovering."))
        lines.append("")
        lat = summary.get("dvpf", {}).get("latency")
        if lat:
            lines += [f"Pose -> command latency during the DVPF flight (`dvpf_command_latency`: "
                      f"vehicle link -> belief tracker -> planner, matched by the pose stamp the "
                      f"command carries): median {lat['median_us']:.0f} us, p90 "
                      f"{lat['p90_us']:.0f} us, p99 {lat['p99_us']:.0f} us over "
                      f"{lat['samples']} commands.", ""]

        # Figures of the DDS flights.
        png = os.path.join(figdir, "dds_flights.png")
        if not reuse(png):
            series = []
            for e in experts:
                if "demo" in flights[e]:
                    dm = flights[e]["demo"]
                    series.append(("demonstration (expert, DDS)", "demonstration", dm[:, 0],
                                   dm[:, 1:4], {"lw": 3.0, "alpha": 0.35}))
            for name in ("vanilla", "dvpf"):
                if name in flights and "pose" in flights[name]:
                    tr, tt = fm.flight_track(flights[name])
                    series.append((f"{name} (learned field, DDS)", name, tt, tr[:, :3], {}))
            if "dvpf" in flights and "pose" in flights["dvpf"]:
                tr, tt = fm.flight_track(flights["dvpf"])
                series.append(("hover baseline", "hover", tt, np.repeat(tr[:1, :3], len(tr), 0),
                               {"ls": "--", "lw": 1.0}))
            if series:
                rf().tracks_figure(series, "DDS flights", png,
                                   note="vehicle link (simulator) poses recorded from DDS")
        if os.path.exists(png):
            lines += ["![The flights over DDS: the expert's demonstration(s), the learned DVPF "
                      "field and the vanilla baseline flown by the planner from the tracker's "
                      "beliefs, and the hover baseline](figures/dds_flights.png)", ""]

    # Figure 4 from the policy learned over DDS.
    h5 = os.path.join(d, "policy.h5")
    png = os.path.join(figdir, "figure4.png")
    if os.path.exists(h5) or reuse(png):
        text = None
        if not reuse(png):
            text = rf().figure4(h5, demo[:, 1:5] if demo is not None else None, png)
            with open(os.path.join(figdir, "figure4.json"), "w") as f:
                json.dump(text, f)
        elif os.path.exists(os.path.join(figdir, "figure4.json")):
            text = json.load(open(os.path.join(figdir, "figure4.json")))
        lines += ["### Figure 4: the learned vector policy field", "",
                  "From the policy the learner service learned over DDS "
                  "(`dds/learner_out/policy.dvpf`, exported with `dvpf_learn export` and read "
                  "with h5py). Left: the commanded velocity at a subsample of lattice cells "
                  "(every 2nd cell in x and y, three altitudes), colour = commanded yaw rate, "
                  "with the demonstrated path. Middle: the constant-altitude slice at the "
                  "demonstration's height over the value function V (colour map, scale bar). "
                  "Right: the vanilla QMDP-RCNN baseline on the same slice. The field is 4-D "
                  "(x, y, z, yaw): each cell shows the yaw bin of largest V. The commands are "
                  "computed as the planner does at a cell (softmax over Q, speed model), before "
                  "the vehicle limits.", ""]
        if text:
            lines += [f"Slice at z = {text['z_m']:.2f} m: mean commanded speed "
                      f"{text['mean_speed_mps']:.2f} m/s; largest commanded yaw rate in the field "
                      f"{text['max_yaw_rate']:.2f} rad/s.", ""]
        if text and "dvpf_tangential_mps" in text:
            lines += [f"Does the field circulate like the demonstration? On the "
                      f"{text['ring_cells']} slice cells within 0.2 m of the 0.8 m circle, the mean "
                      "commanded horizontal velocity along the demonstrated direction of travel / "
                      "towards the centre / its mean magnitude: DVPF "
                      f"{text['dvpf_tangential_mps']:.2f} / {text['dvpf_inward_mps']:.2f} / "
                      f"{text['dvpf_speed_mps']:.2f} m/s, vanilla "
                      f"{text['vanilla_tangential_mps']:.2f} / {text['vanilla_inward_mps']:.2f} / "
                      f"{text['vanilla_speed_mps']:.2f} m/s (a field that flies the circle has "
                      "the tangential part near its magnitude and the inward part near 0; the "
                      "paper's Figure 4 shows such circulation).", ""]
        lines += ["![Figure 4: DVPF vector policy field in 3D with the demonstration, the "
                  "constant-altitude slice over the value function, and the vanilla baseline's "
                  "slice](figures/figure4.png)", ""]

    # Offline rollouts of the policy learned over DDS.
    ev = load(os.path.join(d, "offline_eval.json"))
    if ev:
        t2 = ev["table2"]
        lines += ["### Offline rollouts of the policy learned over DDS (`dvpf_learn evaluate`)", "",
                  "| policy | deviation | max accel | progress | sym. deviation | stuck | coverage |",
                  "|---|---|---|---|---|---|---|"]
        for p in ("dvpf", "vanilla"):
            mm = ev.get("metrics", {}).get(p, {})
            cov = ev.get("coverage", {}).get(p)
            lines.append(f"| {p} | {fmt(t2[p]['deviation'])} | {fmt(t2[p]['max_accel'])} | "
                         f"{100 * mm.get('progress', 0):.0f} % | {fmt(mm.get('symmetric_deviation'))} "
                         f"| {100 * mm.get('stuck_fraction', 0):.0f} % | {fmt(cov)} |")
        lines += ["", "Paper (Table 2, real quadrotor, no fans): DVPF deviation 0.0440, max accel "
                  "0.0319; vanilla 0.2375, 0.1828 (deviation and acceleration / lattice "
                  "diagonal).", ""]
        png = os.path.join(figdir, "dds_policy_offline.png")
        dt = (load(os.path.join(d, "learner_out", "reward.json")) or {}).get("dt_s", 0.0625)
        if reuse(png) or rf().rollouts_figure(os.path.join(d, "offline_rollouts.csv"),
                                               "Policy learned over DDS, offline", png, dt):
            lines += ["![Offline rollouts of the policy learned over DDS from the "
                      "demonstration's start](figures/dds_policy_offline.png)", ""]
    bag = os.path.join(d, "bag_info.txt")
    lines += ["### Bag", ""]
    if os.path.exists(bag):
        lines += ["```", open(bag).read().strip(), "```", ""]
    else:
        lines += ["No bag: `dvpf_bag` (record/replay) is not installed yet; demo.sh's `record` "
                  "stage will record every topic when it is (the flights above are the CSV "
                  "recordings of `dvpf_topic echo`).", ""]
    return lines, summary


def run_section(args):
    info = dict(r[:2] for r in read_tsv(os.path.join(args.out, "run_info.tsv")) if len(r) >= 2)
    stages = [r for r in read_tsv(os.path.join(args.out, "stages.tsv")) if len(r) >= 4]
    import numpy
    try:
        import matplotlib
        mpl = matplotlib.__version__
    except ImportError:
        mpl = "?"
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    cpu = ""
    if os.path.exists("/proc/cpuinfo"):
        m = re.search(r"model name\s*:\s*(.*)", open("/proc/cpuinfo").read())
        cpu = m.group(1) if m else ""
    lines = ["## This run", "",
             "| item | value |", "|---|---|",
             f"| mode | {info.get('mode', '?')} |",
             f"| seed | {args.seed} |",
             f"| DDS vendor(s) | {info.get('dds', '?')} (system nodes {info.get('system_dds', '?')}, "
             f"flights {info.get('flight_dds', '?')}); domain id {info.get('domain_id', '?')} "
             "(leased) |",
             f"| versions | DVPF {sh(['git', '-C', root, 'describe', '--always', '--dirty']) or '?'}; "
             f"Cyclone DDS {deb_version('cyclonedds-dev')}, Fast DDS {deb_version('libfastrtps-dev')}; "
             f"Python {platform.python_version()}, numpy {numpy.__version__}, matplotlib {mpl} |",
             f"| machine | {info.get('cores', os.cpu_count())} cores ({cpu}), {platform.system()} "
             f"{platform.release()} |",
             f"| started | {info.get('started', '?')} |",
             f"| wall time | {args.seconds} s end to end |", ""]
    if stages:
        lines += ["| stage | wall time s | status |", "|---|---|---|"]
        for no, name, secs, status in (r[:4] for r in stages):
            lines.append(f"| {no}. {name} | {secs} | {status} |")
        lines.append("")
    return lines


# ---------------------------------------------------------------- HTML
def inline(text):
    t = html.escape(text, quote=False)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", t)
    return t


# On load: body[data-images] = "<decoded and non-empty>/<all>" (the browser test reads it).
IMAGE_CHECK = ("<script>window.addEventListener('load', () => { const ok = "
               "[...document.images].filter(i => i.complete && i.naturalWidth > 0).length; "
               "document.body.setAttribute('data-images', ok + '/' + document.images.length); "
               "});</script>\n")


def to_html(md_lines, out_dir, title):
    body, i = [], 0
    para = []

    def flush():
        if para:
            body.append("<p>" + inline(" ".join(para)) + "</p>")
            para.clear()

    while i < len(md_lines):
        line = md_lines[i]
        if line.startswith("```"):
            flush()
            j = i + 1
            block = []
            while j < len(md_lines) and not md_lines[j].startswith("```"):
                block.append(md_lines[j])
                j += 1
            body.append("<pre>" + html.escape("\n".join(block)) + "</pre>")
            i = j + 1
            continue
        m = re.match(r"^(#{1,4}) (.*)", line)
        if m:
            flush()
            n = len(m.group(1))
            body.append(f"<h{n}>{inline(m.group(2))}</h{n}>")
        elif line.startswith("|"):
            flush()
            rows = []
            while i < len(md_lines) and md_lines[i].startswith("|"):
                rows.append(md_lines[i])
                i += 1
            cells = [[c.strip() for c in r.strip().strip("|").split("|")] for r in rows]
            out = ["<table>"]
            for k, r in enumerate(cells):
                if k == 1 and all(re.fullmatch(r":?-+:?", c or "-") for c in r):
                    continue
                tag = "th" if k == 0 else "td"
                out.append("<tr>" + "".join(f"<{tag}>{inline(c)}</{tag}>" for c in r) + "</tr>")
            out.append("</table>")
            body.append("\n".join(out))
            continue
        elif re.match(r"^!\[(.*)\]\((.*)\)$", line):
            flush()
            m = re.match(r"^!\[(.*)\]\((.*)\)$", line)
            path = os.path.join(out_dir, m.group(2))
            with open(path, "rb") as f:
                data = base64.b64encode(f.read()).decode()
            body.append(f'<figure><img alt="{html.escape(m.group(1))}" '
                        f'src="data:image/png;base64,{data}"><figcaption>{inline(m.group(1))}'
                        "</figcaption></figure>")
        elif line.startswith("- "):
            flush()
            items = []
            while i < len(md_lines) and md_lines[i].startswith("- "):
                items.append("<li>" + inline(md_lines[i][2:]) + "</li>")
                i += 1
            body.append("<ul>" + "".join(items) + "</ul>")
            continue
        elif not line.strip():
            flush()
        else:
            para.append(line)
        i += 1
    flush()
    css = ("body{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;"
           "line-height:1.45;color:#222}table{border-collapse:collapse;margin:0.8em 0;"
           "font-size:0.85em}td,th{border:1px solid #ccc;padding:3px 7px;text-align:left}"
           "th{background:#f2f2f2}img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}"
           "figcaption{font-size:0.85em;color:#555}code{background:#f4f4f4;padding:0 3px}"
           "pre{background:#f4f4f4;padding:0.6em;overflow-x:auto}")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{css}</style></head><body>\n"
            + "\n".join(body) + "\n" + IMAGE_CHECK + "</body></html>\n")


def main():
    global REUSE
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", default="1")
    ap.add_argument("--seconds", default="?")
    ap.add_argument("--reuse-figures", action="store_true",
                    help="keep the PNGs that exist (only the text is written again)")
    args = ap.parse_args()
    REUSE = args.reuse_figures
    figdir = os.path.join(args.out, "figures")
    os.makedirs(figdir, exist_ok=True)

    lines = ["# DVPF demo report", "",
             f"Generated {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')} by `./dvpf demo` "
             f"(seed {args.seed}, {args.seconds} s end to end). Everything below was computed by "
             "this run; the paper's numbers are quoted for comparison only.", ""]
    dds_lines, summary = dds_sections(args, figdir)
    # The headline: what flew.
    if summary:
        head = []
        for name in ("dvpf", "vanilla"):
            s = summary.get(name)
            if s:
                head.append(f"{name} flew {s['laps']:.2f} lap(s) of the demonstrated circle, "
                            f"{100 * s['progress']:.0f} % of the demonstrated path in order "
                            f"({s['travelled_m']:.1f} m travelled in {s['time_s']:.0f} s)")
        if head:
            lines += ["**Closed loop over DDS:** " + "; ".join(head) + ". Details below.", ""]
    lines += run_section(args)
    lines += dds_lines
    lines += ["## Offline tables (dvpf_sim dataset, dvpf_learn)", ""]
    lines += offline_tables(args, figdir)
    lines += ["## Files", "",
              "- `dds/flights/<flight>/`: the launch file, parameters and logs of each flight; "
              "`pose.csv`, `status.csv`, `cmd_vel.csv`, `estimate.csv` recorded from DDS; "
              "`demo.csv` (expert flights: the planner's demonstration recorder); `latency.txt`",
              "- `dds/learner_out/`: what the learner service wrote (transition model, policy, "
              "metrics); `dds/policy.h5` its HDF5 export; `dds/system.log` the system's log",
              "- `dataset/`: the simulated demonstrations, worlds and manifest",
              "- `table1/*.dvpf`, `table1/*.json`: learned transition models and their metrics",
              "- `table2/*.json`, `table2/*.rollouts.csv`: rollout metrics and every rollout (the "
              "~60 MB policy files are deleted)",
              "- `figures/*.png`: the figures above; `logs/`: one log per stage; `stages.tsv`", ""]
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    with open(os.path.join(args.out, "report.html"), "w") as f:
        f.write(to_html(lines, args.out, "DVPF demo report"))


if __name__ == "__main__":
    main()
