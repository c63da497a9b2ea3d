#!/usr/bin/env python3
"""Reads a DVPF HDF5 export with h5py only (no DVPF code) and checks what a user relies on.

usage: read_model.py FILE {transition|policy} [--layout-probe]
Exit status 0 when every check holds; 1 with the failed check on stderr otherwise.
"""
import sys

import h5py
import numpy as np


def fail(msg):
    print(f"read_model.py: {msg}", file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) < 3:
        fail("usage: read_model.py FILE {transition|policy} [--layout-probe]")
    path, kind = sys.argv[1], sys.argv[2]
    probe = "--layout-probe" in sys.argv[3:]
    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != "dvpf-model-hdf5":
            fail("format attribute missing")
        if int(f.attrs["format_version"]) != 1:
            fail("format_version is not 1")
        if f.attrs.get("kind") != kind:
            fail(f"kind is {f.attrs.get('kind')!r}, expected {kind!r}")
        shape = tuple(int(v) for v in f["lattice/shape"][()])
        nyaw, nz, ny, nx = shape
        for name, n in (("x_m", nx), ("y_m", ny), ("z_m", nz), ("yaw_rad", nyaw)):
            axis = f["lattice/" + name][()]
            if axis.shape != (n,) or not np.all(np.diff(axis) > 0):
                fail(f"lattice/{name}: shape {axis.shape} or not increasing")
        names = ["lattice/x_m", "transition/dt_s", "transition/action_scale",
                 "transition/kernels", "transition/logits"]
        if kind == "policy":
            names += [f"{p}/{t}" for p in ("dvpf", "vanilla") for t in ("R", "Q", "V")]
            names += ["speed_model/weight", "speed_model/weighted_speed", "policy/gamma"]
        for name in names:
            if "units" not in f[name].attrs or "description" not in f[name].attrs:
                fail(f"{name}: units or description missing")
        kernels = f["transition/kernels"][()]
        if kernels.shape != (8, 3, 3, 3, 3):
            fail(f"kernels shape {kernels.shape}")
        if not np.allclose(kernels.reshape(8, -1).sum(axis=1), 1.0, atol=1e-9):
            fail("a kernel does not sum to 1")
        if [a.decode() if isinstance(a, bytes) else a for a in f["transition/actions"][()]] != [
                "+x", "-x", "+y", "-y", "+z", "-z", "+yaw", "-yaw"]:
            fail("actions")
        if kind == "policy":
            for p in ("dvpf", "vanilla"):
                if f[p + "/Q"].shape != (8,) + shape or f[p + "/R"].shape != (8,) + shape:
                    fail(f"{p}: Q/R shape {f[p + '/Q'].shape}")
                if f[p + "/V"].shape != shape:
                    fail(f"{p}: V shape")
            if f["speed_model/weight"].shape != shape:
                fail("speed_model/weight shape")
            if not 0.0 <= float(f["policy/gamma"][()]) < 1.0:
                fail("gamma out of [0, 1)")
            if probe:
                q = f["dvpf/Q"][()]
                expect = (np.arange(8)[:, None] * 1000 +
                          np.arange(nyaw * nz * ny * nx)[None, :]).reshape(q.shape)
                if not np.array_equal(q, expect.astype(np.float32)):
                    fail("layout probe: Q[a, yaw, z, y, x] != a * 1000 + flat index")
    return 0


if __name__ == "__main__":
    sys.exit(main())
