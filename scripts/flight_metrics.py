"""Metrics of the flights the demo recorded from DDS (scripts/demo.sh, OUT/dds/flights/*).

path_progress and stuck_fraction are ports of dvpf_core's (src/dvpf_core/src/planning/
path_metrics.cpp, same defaults), so the DDS flights are scored like the offline rollouts;
test/demo/flight_metrics_test.py checks the port on cases with known answers.
"""
import bisect
import csv
import math
import os
import re

import numpy as np

PATH_SPACING_M = 0.2
ON_PATH_M = 0.3
SEARCH_WINDOW_M = 1.5
STUCK_WINDOW_S = 2.0
STUCK_DISPLACEMENT_M = 0.3

MODES = {0: "idle", 1: "armed", 2: "flying", 3: "hold", 4: "landing", 5: "landed", 6: "error"}


def decimate_path(path, spacing_m=PATH_SPACING_M):
    path = np.asarray(path, dtype=float)[:, :3]
    out = [path[0]]
    for p in path[1:]:
        if np.linalg.norm(p - out[-1]) >= spacing_m:
            out.append(p)
    if np.linalg.norm(path[-1] - out[-1]) > 0.0:
        out.append(path[-1])
    return np.array(out)


def path_arc_length(path):
    pts = decimate_path(path)
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))) if len(pts) > 1 else 0.0


def path_progress(rollout, path):
    """Share of the demonstrated path's arc length flown along it, in order (core::path_progress)."""
    rollout = np.asarray(rollout, dtype=float)[:, :3]
    pts = decimate_path(path)
    if len(pts) < 2:
        return 1.0 if np.all(np.linalg.norm(rollout - pts[0], axis=1) <= ON_PATH_M) else 0.0
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    total = cum[-1]
    tol2 = ON_PATH_M * ON_PATH_M
    s_cur = 0.0
    flown = 0.0
    prev = rollout[0]
    cum_list = cum.tolist()
    for p in rollout:
        step = p - prev
        prev = p
        lo = bisect.bisect_left(cum_list, s_cur - SEARCH_WINDOW_M)
        lo = lo - 1 if lo > 0 else 0
        hi = min(len(pts) - 1, bisect.bisect_right(cum_list, s_cur + SEARCH_WINDOW_M))
        best = (math.inf, 0.0, None)
        for i in range(lo, hi):
            ab = pts[i + 1] - pts[i]
            len_sq = float(ab @ ab)
            t = min(max(float((p - pts[i]) @ ab) / len_sq, 0.0), 1.0) if len_sq > 0 else 0.0
            s = cum[i] + t * (cum[i + 1] - cum[i])
            if abs(s - s_cur) > SEARCH_WINDOW_M:
                continue
            d = pts[i] + t * ab - p
            d2 = float(d @ d)
            if d2 < best[0]:
                best = (d2, s, ab)
        if best[0] <= tol2:
            if float(step @ best[2]) >= 0.0 and best[1] > s_cur:
                flown += best[1] - s_cur
                s_cur = best[1]
            continue
        if float(step @ step) > 0.0:
            for k in range(hi, len(pts) - 1):
                ab = pts[k + 1] - pts[k]
                len_sq = float(ab @ ab)
                if len_sq <= 0.0 or float(step @ ab) <= 0.0:
                    continue
                t = min(max(float((p - pts[k]) @ ab) / len_sq, 0.0), 1.0)
                s = cum[k] + t * (cum[k + 1] - cum[k])
                d = pts[k] + t * ab - p
                if s > s_cur + SEARCH_WINDOW_M and float(d @ d) <= tol2:
                    s_cur = s
                    break
    return min(max(flown / total, 0.0), 1.0)


def stuck_fraction(states, dt_s):
    states = np.asarray(states, dtype=float)[:, :3]
    w = max(1, int(round(STUCK_WINDOW_S / dt_s)))
    if len(states) <= w:
        return 1.0 if np.linalg.norm(states[-1] - states[0]) < STUCK_DISPLACEMENT_M else 0.0
    d = np.linalg.norm(states[w:] - states[:-w], axis=1)
    return float(np.mean(d < STUCK_DISPLACEMENT_M))


def distance_to_path(points, path):
    """Distance (m) from each point to the polyline through path (x, y, z)."""
    points = np.asarray(points, dtype=float)[:, :3]
    path = np.asarray(path, dtype=float)[:, :3]
    if len(path) == 1:
        return np.linalg.norm(points - path[0], axis=1)
    a, b = path[:-1], path[1:]
    ab = b - a
    len_sq = np.maximum(np.sum(ab * ab, axis=1), 1e-18)
    best = np.full(len(points), np.inf)
    for k in range(0, len(points), 2000):  # chunks: points x segments
        p = points[k:k + 2000, None, :]
        t = np.clip(np.sum((p - a) * ab, axis=2) / len_sq, 0.0, 1.0)
        d = np.linalg.norm(a + t[..., None] * ab - p, axis=2)
        best[k:k + 2000] = d.min(axis=1)
    return best


def read_csv(path):
    """Rows of a dvpf_topic echo --csv file (or a demonstration CSV) as dicts; [] when missing."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f)]


def col(rows, name):
    return np.array([float(r[name]) for r in rows]) if rows else np.zeros(0)


def truthy(v):
    return str(v).strip().lower() in ("1", "true", "yes")


def load_flight(folder):
    """Poses, commands, status of one recorded flight (dvpf_topic echo CSVs)."""
    pose = read_csv(os.path.join(folder, "pose.csv"))
    cmd = read_csv(os.path.join(folder, "cmd_vel.csv"))
    status = read_csv(os.path.join(folder, "status.csv"))
    est = read_csv(os.path.join(folder, "estimate.csv"))
    f = {"name": os.path.basename(folder), "folder": folder}
    if pose:
        t = col(pose, "header.stamp_ns")
        order = np.argsort(t, kind="stable")
        f["pose_t_ns"] = t[order]
        f["pose"] = np.stack([col(pose, k)[order] for k in ("x_m", "y_m", "z_m", "yaw_rad")], axis=1)
    if cmd:
        f["cmd_t_ns"] = col(cmd, "header.stamp_ns")
        f["cmd"] = np.stack([col(cmd, k) for k in ("vx_mps", "vy_mps", "vz_mps", "yaw_rate_radps")],
                            axis=1)
    if est:
        f["estimate"] = np.stack([col(est, k) for k in ("x_m", "y_m", "z_m")], axis=1)
    f["status"] = status
    demo = os.path.join(folder, "demo.csv")
    if os.path.exists(demo):
        rows = read_csv(demo)
        f["demo"] = np.stack([col(rows, k) for k in ("t", "x", "y", "z", "yaw")], axis=1)
    lat = os.path.join(folder, "latency.txt")
    if os.path.exists(lat):
        text = open(lat).read()
        m = re.search(r"samples (\d+), median ([0-9.]+) us, p90 ([0-9.]+) us, p99 ([0-9.]+) us", text)
        if m:
            f["latency"] = {"samples": int(m.group(1)), "median_us": float(m.group(2)),
                            "p90_us": float(m.group(3)), "p99_us": float(m.group(4))}
    return f


def flight_track(f):
    """The flown part: poses from the planner's first command on (x, y, z, yaw) and their times (s)."""
    if "pose" not in f:
        return np.zeros((0, 4)), np.zeros(0)
    t = f["pose_t_ns"]
    start = f["cmd_t_ns"].min() if "cmd_t_ns" in f and len(f["cmd_t_ns"]) else t[0]
    keep = t >= start
    return f["pose"][keep], (t[keep] - start) * 1e-9


def status_summary(status):
    events = 0
    prev = False
    modes = []
    for r in status:
        fs = truthy(r.get("failsafe_active", "0"))
        if fs and not prev:
            events += 1
        prev = fs
        m = MODES.get(int(float(r.get("mode", 0))), r.get("mode"))
        if not modes or modes[-1] != m:
            modes.append(m)
    last = status[-1] if status else {}
    collided = sum(1 for a, b in zip([None] + status[:-1], status)
                   if int(float(b.get("mode", 0))) == 6 and
                   (a is None or int(float(a.get("mode", 0))) != 6))
    return {"failsafe_events": events, "modes": modes, "collisions": collided,
            "rejected": int(float(last.get("rejected_commands", 0) or 0)),
            "saturated": int(float(last.get("saturated_commands", 0) or 0)),
            "status_messages": len(status)}


def score(track, times, path):
    """Closed-loop metrics of a flown track against a demonstrated path (x, y, z)."""
    if len(track) < 2:
        return None
    d = distance_to_path(track, path)
    dt = float(np.median(np.diff(times))) if len(times) > 1 else 0.01
    travelled = float(np.sum(np.linalg.norm(np.diff(track[:, :3], axis=0), axis=1)))
    prog = path_progress(track, path)
    return {"time_s": float(times[-1] - times[0]), "poses": int(len(track)),
            "travelled_m": travelled, "mean_dev_m": float(d.mean()), "max_dev_m": float(d.max()),
            "progress": prog, "progress_m": prog * path_arc_length(path),
            "stuck": stuck_fraction(track, max(dt, 1e-3))}


def swept_angle(track, centre=(0.0, 0.0, 1.0), radius_m=0.8, tol_m=0.3):
    """Net angle (rad, signed: counter-clockwise > 0) swept around the circle's centre while
    within tol_m of the circle (radius and altitude)."""
    track = np.asarray(track, dtype=float)
    if len(track) < 2:
        return 0.0
    rel = track[:, :2] - np.asarray(centre[:2])
    r = np.hypot(rel[:, 0], rel[:, 1])
    th = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    on = (np.abs(r - radius_m) < tol_m) & (np.abs(track[:, 2] - centre[2]) < tol_m)
    valid = on[1:] & on[:-1]
    return float(np.sum(np.diff(th)[valid]))


def laps_on_circle(track, demo_track, **kw):
    """Laps flown on the demonstrated circle in the demonstration's direction (net, >= 0)."""
    direction = np.sign(swept_angle(demo_track, **kw)) or 1.0
    return max(0.0, direction * swept_angle(track, **kw)) / (2.0 * np.pi)
