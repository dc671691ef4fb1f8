#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Reference GLCM and texture properties from scikit-image, for phenoarm's tests and bench.

Reads a level image written as whitespace-separated integers (one image row per line),
computes graycomatrix(symmetric=True, normed=True) and graycoprops, and prints JSON:
  {"skimage_version", "glcm": [d][a][i][j] flattened, "props": {name: [[d][a]]},
   "seconds_per_call": float (only with --repeat)}
Exit code 3 when scikit-image is missing (so callers can skip with a clear message).
Run with Debian's interpreter (/usr/bin/python3) where python3-skimage is installed.
"""
import argparse
import json
import sys
import time

try:
    import numpy as np
    import skimage
    from skimage.feature import graycomatrix, graycoprops
except ImportError as exc:  # pragma: no cover - exercised by the skip path
    print(f"scikit-image not available: {exc}; install python3-skimage", file=sys.stderr)
    sys.exit(3)

PROPS = ["contrast", "dissimilarity", "homogeneity", "energy", "correlation", "ASM"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("image", help="text file of integer levels, one row per line")
    ap.add_argument("--levels", type=int, required=True)
    ap.add_argument("--distances", type=int, nargs="+", default=[1])
    ap.add_argument("--angles", type=float, nargs="+", default=[0.0])
    ap.add_argument("--repeat", type=int, default=0,
                    help="also time graycomatrix+graycoprops over this many calls")
    ap.add_argument("--no-matrix", action="store_true", help="leave the matrix out of the JSON")
    args = ap.parse_args()

    image = np.loadtxt(args.image, dtype=np.int64, ndmin=2).astype(np.uint8)

    def run():
        P = graycomatrix(image, args.distances, args.angles, levels=args.levels,
                         symmetric=True, normed=True)
        return P, {p: graycoprops(P, p) for p in PROPS}

    P, props = run()
    out = {"skimage_version": skimage.__version__,
           "props": {k: v.tolist() for k, v in props.items()}}
    if not args.no_matrix:
        # [i][j][d][a] -> [d][a][i][j], the layout of phenoarm::core::Glcm.
        out["glcm"] = np.transpose(P, (2, 3, 0, 1)).ravel().tolist()
    if args.repeat > 0:
        t0 = time.perf_counter()
        for _ in range(args.repeat):
            run()
        out["seconds_per_call"] = (time.perf_counter() - t0) / args.repeat
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
