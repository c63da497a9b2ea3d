#!/usr/bin/env python3
"""Tests that scripts/flight_metrics.py (the report's port of core::path_progress,
stuck_fraction and the distance to a path) gives the answers dvpf_core's own tests state:
the whole path in order ~1, backwards ~0, a hover 0, half the path 0.5, a lap flown twice
saturates at 1, a parallel offset beyond on_path_m 0; and that a recorded flight folder of
dvpf_topic CSVs loads (stamps, poses, failsafe events).

usage: flight_metrics_test.py --root REPO
"""
import argparse
import os
import sys
import tempfile

import numpy as np

RESULTS = []


def check(name, ok, detail=""):
    RESULTS.append(bool(ok))
    print(f"[{'PASS' if ok else 'FAIL'}] {name}" + (f": {detail}" if detail else ""))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    sys.path.insert(0, os.path.join(ap.parse_args().root, "scripts"))
    import flight_metrics as fm

    th = np.linspace(0.0, 2.0 * np.pi, 400)
    circle = np.stack([0.8 * np.cos(th), 0.8 * np.sin(th), np.ones_like(th)], axis=1)
    check("arc length of a 0.8 m circle", abs(fm.path_arc_length(circle) - 2 * np.pi * 0.8) < 0.05,
          f"{fm.path_arc_length(circle):.3f}")
    check("the path itself: progress 1", fm.path_progress(circle, circle) > 0.99)
    check("backwards: progress 0", fm.path_progress(circle[::-1], circle) < 0.05)
    check("a hover at the start: progress 0", fm.path_progress(np.repeat(circle[:1], 300, 0),
                                                               circle) == 0.0)
    half = fm.path_progress(circle[:200], circle)
    check("half the path: progress 0.5", abs(half - 0.5) < 0.03, f"{half:.3f}")
    check("two laps: saturates at 1", fm.path_progress(np.concatenate([circle, circle]),
                                                       circle) > 0.99)
    off = circle + np.array([0.0, 0.0, 0.5])
    check("0.5 m above the path (beyond on_path 0.3 m): 0", fm.path_progress(off, circle) == 0.0)
    d = fm.distance_to_path(off, circle)
    check("distance to the path", np.allclose(d, 0.5, atol=1e-6), f"{d.min():.3f}..{d.max():.3f}")
    check("stuck: a hover 1, the circle at 1 m/s 0",
          fm.stuck_fraction(np.repeat(circle[:1], 500, 0), 0.01) == 1.0 and
          fm.stuck_fraction(circle, 5.03 / 400) == 0.0)

    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "pose.csv"), "w") as f:
            f.write("header.stamp_ns,x_m,y_m,z_m,yaw_rad\n")
            for k in range(300):
                f.write(f"{1000000000 + k * 10000000},{circle[k, 0]},{circle[k, 1]},1.0,0.0\n")
        with open(os.path.join(tmp, "cmd_vel.csv"), "w") as f:
            f.write("header.stamp_ns,vx_mps,vy_mps,vz_mps,yaw_rate_radps\n")
            f.write("1500000000,0.1,0,0,0\n")
        with open(os.path.join(tmp, "status.csv"), "w") as f:
            f.write("header.stamp_ns,mode,failsafe_active,rejected_commands,saturated_commands\n")
            for k, (mode, fs) in enumerate([(2, "false"), (3, "true"), (3, "true"), (2, "false"),
                                            (4, "true"), (5, "true")]):
                f.write(f"{k},{mode},{fs},0,{k}\n")
        fl = fm.load_flight(tmp)
        track, times = fm.flight_track(fl)
        check("a flight starts at the planner's first command", len(track) == 250 and
              abs(times[0]) < 1e-9 and abs(times[-1] - 2.49) < 1e-6, f"{len(track)} poses")
        st = fm.status_summary(fl["status"])
        check("failsafe events are the rising edges", st["failsafe_events"] == 2 and
              st["modes"] == ["flying", "hold", "flying", "landing", "landed"] and
              st["saturated"] == 5, f"{st}")
    passed = sum(RESULTS)
    print(f"{passed} passed, {len(RESULTS) - passed} failed")
    return 0 if all(RESULTS) else 1


if __name__ == "__main__":
    sys.exit(main())
