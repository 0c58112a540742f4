#!/usr/bin/python3
"""Writes a SYNTHETIC legacy photon map for benchmarks (not a POV-Ray map; never for tests of
real-map behaviour): tools/synthetic_map.py PHOTONS FILE [SEED].

90% surface and 10% media photons; random locations in [-10, 10]^3, random RGBE bytes and info
bytes 0..2, direction codes uniform over the legacy codes POV-Ray writes (theta -63..63, phi
-126..126), padding 0. Layout of docs/format.md, little-endian, no trailer. Written in chunks
of 2^20 records, so memory stays small for any PHOTONS."""
import sys

import numpy as np

from output_file import output_path

n, path = int(sys.argv[1]), sys.argv[2]
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 20261213
media = n // 10
rng = np.random.default_rng(seed)
rec = np.dtype([("loc", "<f4", 3), ("rgbe", "u1", 4), ("info", "u1"), ("theta", "i1"),
                ("phi", "i1"), ("pad", "u1")])
assert rec.itemsize == 20
with output_path(path) as tmp, open(tmp, "wb") as f:
    for count in (n - media, media):
        f.write(np.int32(count).tobytes())
        left = count
        while left:
            k = min(left, 1 << 20)
            r = np.zeros(k, rec)
            r["loc"] = rng.uniform(-10, 10, (k, 3))
            r["rgbe"] = rng.integers(0, 256, (k, 4))
            r["info"] = rng.integers(0, 3, k)
            r["theta"] = rng.integers(-63, 64, k)
            r["phi"] = rng.integers(-126, 127, k)
            f.write(r.tobytes())
            left -= k
