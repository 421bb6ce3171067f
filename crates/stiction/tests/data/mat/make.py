#!/usr/bin/env python3
"""The MATLAB fixtures of tests/all/mat_data.rs, written by scipy.io.savemat (an independent
MAT v5 writer): `python3 make.py` (needs scipy and numpy) rewrites them.

- columns.mat (uncompressed, v5): t (n x 1 double), x (n x 1 double), f (1 x n single, a row
  vector), k (n x 1 int32), M (n x 3 double: columns 1..3 are t, 2t, 3t), s (1 x 1), name (a
  char array), c (a complex column), i16, u8, i64 (integer classes), b (a logical)
- compressed.mat: the same, zlib-compressed (do_compression=True, MATLAB's default -v7)
- gap.mat: t and x with a NaN in x (row 3)
"""
import numpy as np
import scipy.io as sio

n = 12
t = np.arange(n, dtype=float).reshape(n, 1) * 0.1
x = np.sin(t)
data = {
    "t": t,
    "x": x,
    "f": (np.cos(t).ravel().astype(np.float32)).reshape(1, n),
    "k": np.arange(n, dtype=np.int32).reshape(n, 1) * 3,
    "M": np.hstack([t, 2 * t, 3 * t]),
    "s": np.array([[2.5]]),
    "name": "drive",
    "c": (t + 1j * t),
    # the other integer classes and a logical: each i as that class
    "i16": np.arange(n, dtype=np.int16).reshape(n, 1) - 5,
    "u8": np.arange(n, dtype=np.uint8).reshape(n, 1),
    "i64": np.arange(n, dtype=np.int64).reshape(n, 1) * -7,
    "b": (np.arange(n) % 2 == 1).reshape(n, 1),
}
sio.savemat("columns.mat", data, do_compression=False, oned_as="column")
sio.savemat("compressed.mat", data, do_compression=True, oned_as="column")
g = x.copy()
g[2, 0] = np.nan
sio.savemat("gap.mat", {"t": t, "x": g}, oned_as="column")
