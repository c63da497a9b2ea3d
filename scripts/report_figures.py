"""Figures of the demo report (matplotlib, Agg backend, PNG).

- figure4(): the paper's Figure 4 from a learned policy (HDF5 export of a DVPF-POLICY file,
  `dvpf_learn export`): the vector policy field in 3D (arrows at a subsample of cells, colour =
  commanded yaw rate) with the demonstrated path, and the constant-altitude slice at the
  demonstration's height over the value function; the vanilla baseline's slice beside it.
- tracks_figure(): top view and altitude over time of demonstration, DVPF, vanilla (and the
  hover baseline), from the DDS flights or from offline rollouts.

The field is computed as core::VectorPolicyField does at lattice points (a belief on one cell):
y = softmax(Q / temperature), d = sum_j y_j e_j (scaled axes), command = d / |d|_1 * speed
(the speed model's shrinkage mean), times the action scale per axis; vanilla: the argmax
action's unit basis velocity at vanilla_scaled_speed.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402

COLOURS = {"demonstration": "#222222", "dvpf": "#1f77b4", "vanilla": "#d62728", "hover": "#2ca02c"}
DPI = 110


def load_policy(h5path):
    import h5py
    with h5py.File(h5path, "r") as f:
        p = {
            "x": f["lattice/x_m"][()], "y": f["lattice/y_m"][()], "z": f["lattice/z_m"][()],
            "yaw": f["lattice/yaw_rad"][()],
            "scale": f["transition/action_scale"][()],
            "temperature": float(f["policy/temperature"][()]),
            "min_l1": float(f["policy/min_direction_l1"][()]),
            "vanilla_speed": float(f["policy/vanilla_scaled_speed"][()]),
            "w": f["speed_model/weight"][()], "ws": f["speed_model/weighted_speed"][()],
            "gm": float(f["speed_model/global_mean"][()]),
            "prior": float(f["speed_model/prior_weight"][()]),
        }
        for kind in ("dvpf", "vanilla"):
            p[kind + "_Q"] = f[kind + "/Q"][()].astype(np.float64)
            p[kind + "_V"] = f[kind + "/V"][()].astype(np.float64)
    return p


def field(p, kind):
    """Commanded velocity (vx, vy, vz, yaw rate) at every lattice cell: [4, nyaw, nz, ny, nx]."""
    q = p[kind + "_Q"]
    scale = np.asarray(p["scale"], dtype=float).reshape(4, 1, 1, 1, 1)
    if kind == "dvpf":
        z = q / p["temperature"]
        z = np.exp(z - z.max(axis=0, keepdims=True))
        y = z / z.sum(axis=0, keepdims=True)
        d = np.stack([y[0] - y[1], y[2] - y[3], y[4] - y[5], y[6] - y[7]])
        l1 = np.abs(d).sum(axis=0)
        speed = (p["ws"] + p["prior"] * p["gm"]) / (p["w"] + p["prior"])
        v = np.where(l1 >= p["min_l1"], d / np.maximum(l1, 1e-12) * speed, 0.0)
        return v * scale
    a = np.argmax(q, axis=0)
    v = np.zeros((4,) + a.shape)
    speed = p["vanilla_speed"] if p["vanilla_speed"] > 0 else p["gm"]
    for j in range(8):
        v[j // 2][a == j] = (1.0 if j % 2 == 0 else -1.0) * speed
    return v * scale


def yaw_index(p, demo):
    """[nz, ny, nx] yaw bin per cell: the yaw of the nearest demonstrated point (x, y, z);
    without a demonstration, the bin of largest V (DVPF)."""
    nz, ny, nx = len(p["z"]), len(p["y"]), len(p["x"])
    if demo is None or demo.shape[1] < 4:
        return np.argmax(p["dvpf_V"], axis=0)
    Z, Y, X = np.meshgrid(p["z"], p["y"], p["x"], indexing="ij")
    cells = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    pts = demo[:: max(1, len(demo) // 400), :4]
    best = np.full(len(cells), np.inf)
    yaw = np.zeros(len(cells))
    for q in pts:
        d = np.sum((cells - q[:3]) ** 2, axis=1)
        closer = d < best
        best[closer] = d[closer]
        yaw[closer] = q[3]
    step = 2.0 * np.pi / len(p["yaw"])
    k = np.round((np.mod(yaw + np.pi, 2.0 * np.pi)) / step).astype(int) % len(p["yaw"])
    return k.reshape(nz, ny, nx)


def at_yaw(v, V, k):
    """The field [4, nz, ny, nx] and V [nz, ny, nx] at yaw bin k[nz, ny, nx]."""
    kk = k[None]
    return np.take_along_axis(v, kk[None].repeat(4, axis=0), axis=1)[:, 0], \
        np.take_along_axis(V, kk, axis=0)[0]


def zoom(p, demo, margin=0.9):
    """Index ranges (x, y) of the lattice around the demonstration."""
    if demo is None:
        return slice(None), slice(None)
    lo, hi = demo[:, :2].min(axis=0) - margin, demo[:, :2].max(axis=0) + margin
    ix = np.where((p["x"] >= lo[0]) & (p["x"] <= hi[0]))[0]
    iy = np.where((p["y"] >= lo[1]) & (p["y"] <= hi[1]))[0]
    return slice(ix[0], ix[-1] + 1), slice(iy[0], iy[-1] + 1)


def _slice_panel(ax, p, kind, iz, demo, fig, title, k):
    v, V = at_yaw(field(p, kind), p[kind + "_V"], k)
    sx, sy = zoom(p, demo)
    xs, ys = p["x"][sx], p["y"][sy]
    X, Y = np.meshgrid(xs, ys)
    Vs = V[iz][sy, sx]
    mesh = ax.pcolormesh(X, Y, Vs, cmap="viridis", shading="auto")
    cb = fig.colorbar(mesh, ax=ax, fraction=0.046, pad=0.04)
    cb.set_label(f"value function V ({kind})")
    u, w = v[0, iz][sy, sx], v[1, iz][sy, sx]
    try:
        ax.streamplot(xs, ys, u, w, color=(1, 1, 1, 0.35), density=1.0, linewidth=0.7,
                      arrowsize=0.6)
    except ValueError:
        pass  # a field without any motion on this slice
    ax.quiver(X, Y, u, w, color="white", angles="xy", scale_units="xy",
              scale=max(1e-6, float(np.hypot(u, w).max())) / 0.22, width=0.004)
    if demo is not None:
        near = np.abs(demo[:, 2] - p["z"][iz]) < 0.3
        ax.plot(demo[:, 0], demo[:, 1], color="black", lw=1.6, alpha=0.45, label="demonstration")
        ax.plot(np.where(near, demo[:, 0], np.nan), np.where(near, demo[:, 1], np.nan),
                color="black", lw=2.0)
        ax.plot(demo[0, 0], demo[0, 1], "o", color="black", ms=5)
        ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")


def figure4(h5path, demo, out_png):
    """demo: [n, >=4] demonstrated path (x, y, z, yaw) or None. Returns a short text of what is drawn."""
    p = load_policy(h5path)
    z_demo = float(np.median(demo[:, 2])) if demo is not None else float(np.mean(p["z"]))
    iz = int(np.argmin(np.abs(p["z"] - z_demo)))
    k = yaw_index(p, demo)
    v, V = at_yaw(field(p, "dvpf"), p["dvpf_V"], k)
    fig = plt.figure(figsize=(19, 6.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.35, 1, 1])
    ax = fig.add_subplot(gs[0], projection="3d")
    # Subsample around the demonstration: every 2nd cell in x and y, three altitudes.
    sx, sy = zoom(p, demo)
    xs = np.arange(len(p["x"]))[sx][::2]
    ys = np.arange(len(p["y"]))[sy][::2]
    zs = sorted({max(0, iz - 3), iz, min(len(p["z"]) - 1, iz + 3)})
    Zi, Yi, Xi = np.meshgrid(zs, ys, xs, indexing="ij")
    vel = v[:, Zi, Yi, Xi].reshape(4, -1)
    pts = np.stack([p["x"][Xi].ravel(), p["y"][Yi].ravel(), p["z"][Zi].ravel()])
    norm = mcolors.TwoSlopeNorm(vmin=-max(1e-6, np.abs(vel[3]).max()), vcenter=0.0,
                                vmax=max(1e-6, np.abs(vel[3]).max()))
    cmap = plt.get_cmap("coolwarm")
    c = cmap(norm(vel[3]))
    c = np.concatenate([c, np.repeat(c, 2, axis=0)])  # shaft, then the two head lines
    vmax = max(1e-6, float(np.linalg.norm(vel[:3], axis=0).max()))
    ax.quiver(pts[0], pts[1], pts[2], vel[0], vel[1], vel[2], length=0.4 / vmax,
              normalize=False, colors=c, linewidth=0.9, arrow_length_ratio=0.3)
    if demo is not None:
        ax.plot(demo[:, 0], demo[:, 1], demo[:, 2], color="black", lw=2.2, label="demonstration")
        ax.legend(loc="upper left", fontsize=7)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, fraction=0.03, pad=0.08, shrink=0.7)
    cb.set_label("commanded yaw rate (rad/s)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"DVPF vector policy field (arrow length ~ commanded speed, longest "
                 f"{vmax:.2f} m/s;\nevery 2nd cell in x, y; 3 altitudes; yaw of the nearest demonstrated point)",
                 fontsize=9)
    z_level = float(p["z"][iz])
    _slice_panel(fig.add_subplot(gs[1]), p, "dvpf", iz, demo, fig,
                 f"DVPF: slice at z = {z_level:.2f} m (the demonstration's height)\n"
                 "arrows and stream lines: commanded (vx, vy) over V", k)
    _slice_panel(fig.add_subplot(gs[2]), p, "vanilla", iz, demo, fig,
                 "vanilla QMDP-RCNN baseline: same slice\nargmax action at the nominal speed over V", k)
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)
    speed = np.linalg.norm(v[:3, iz], axis=0)
    out = {"z_m": z_level, "mean_speed_mps": float(speed.mean()),
           "max_yaw_rate": float(np.abs(v[3]).max())}
    out.update(circulation(p, demo, iz, k))
    return out


def circulation(p, demo, iz, k, radius_m=0.8, band_m=0.2):
    """On the slice cells within band_m of the demonstrated circle (centre = the mean of the
    demonstration in x, y): the mean commanded velocity along the demonstrated direction of
    travel (tangential, m/s) and towards the centre (inward), per policy."""
    if demo is None:
        return {}
    c = demo[:, :2].mean(axis=0)
    th = np.unwrap(np.arctan2(demo[:, 1] - c[1], demo[:, 0] - c[0]))
    direction = 1.0 if th[-1] - th[0] >= 0 else -1.0  # counter-clockwise > 0
    X, Y = np.meshgrid(p["x"], p["y"])
    rx, ry = X - c[0], Y - c[1]
    r = np.hypot(rx, ry)
    ring = np.abs(r - radius_m) < band_m
    res = {"ring_cells": int(ring.sum())}
    for kind in ("dvpf", "vanilla"):
        v, _ = at_yaw(field(p, kind), p[kind + "_V"], k)
        u, w = v[0, iz], v[1, iz]
        tang = direction * (-ry * u + rx * w) / np.maximum(r, 1e-9)
        inward = -(rx * u + ry * w) / np.maximum(r, 1e-9)
        res[kind + "_tangential_mps"] = float(tang[ring].mean())
        res[kind + "_inward_mps"] = float(inward[ring].mean())
        res[kind + "_speed_mps"] = float(np.hypot(u, w)[ring].mean())
    return res


def load_rollouts(path):
    """{(policy, demo, seed): array [n, 5] of t, x, y, z, yaw} from --rollouts-csv."""
    tracks = {}
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["policy"], int(row["demo"]), int(row["seed"]))
            tracks.setdefault(key, []).append(
                [float(row["t"]), float(row["x"]), float(row["y"]), float(row["z"]), float(row["yaw"])])
    return {k: np.array(v) for k, v in tracks.items()}


def tracks_figure(series, title, out_png, note=""):
    """series: list of (label, policy-key for the colour, times [n], xyz [n, 3], style dict)."""
    fig, (top, alt) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [1, 1.5]})
    seen = set()
    for label, key, t, xyz, style in series:
        kw = {"color": COLOURS.get(key, "#777777"), "lw": 1.4, "alpha": 0.9}
        kw.update(style)
        lab = label if label not in seen else None
        seen.add(label)
        if len(xyz) == 1 or np.ptp(xyz[:, :2], axis=0).max() < 1e-3 and key == "hover":
            top.plot(xyz[0, 0], xyz[0, 1], marker="x", ms=10, mew=2, ls="none", label=lab,
                     color=kw["color"])
        else:
            top.plot(xyz[:, 0], xyz[:, 1], label=lab, **kw)
            top.plot(xyz[0, 0], xyz[0, 1], "o", color=kw["color"], ms=4)
        alt.plot(t, xyz[:, 2], label=lab, **kw)
    # Altitude: the arena (0 .. 2.5 m); a track that leaves it is clipped and named.
    gone = [(label, float(xyz[:, 2].max())) for label, _, _, xyz, _ in series
            if len(xyz) and xyz[:, 2].max() > 2.5]
    if gone:
        alt.set_ylim(0.0, 2.5)
        alt.text(0.02, 0.97, "; ".join(f"{l}: up to {z:.1f} m (clipped)" for l, z in gone),
                 transform=alt.transAxes, va="top", fontsize=8, color="#aa0000")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_title(f"{title}: top view (dot: start)", fontsize=10)
    top.grid(alpha=0.3)
    top.legend(fontsize=8, loc="best")
    alt.set_xlabel("time (s)")
    alt.set_ylabel("altitude z (m)")
    alt.set_title(f"{title}: altitude over time" + (f"\n{note}" if note else ""), fontsize=10)
    alt.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=DPI)
    plt.close(fig)


def rollouts_figure(rollouts_csv, title, out_png, dt_s=0.0625):
    """The rollouts CSV counts steps in t: times are t * dt_s (the model's filter step)."""
    tracks = load_rollouts(rollouts_csv)
    if not tracks:
        return False
    series = []
    for policy, style in (("demonstration", {"lw": 3.0, "alpha": 0.35}), ("vanilla", {}),
                          ("dvpf", {})):
        for (p, demo, seed), a in sorted(tracks.items()):
            if p != policy or seed != 0:
                continue
            series.append((policy, policy, (a[:, 0] - a[0, 0]) * dt_s, a[:, 1:4], style))
    if not series:
        return False
    tracks_figure(series, title, out_png, note="offline rollouts (kinematic point), seed 0 "
                  "of every demonstration's start")
    return True
