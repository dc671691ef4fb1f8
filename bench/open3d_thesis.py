#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The thesis pipeline's filtering and clustering with Open3D, timed per stage.

A straightforward Python + Open3D version of what bench-pipeline times in C++, run on the
same clouds: bench-pipeline writes, per simulated plant, a folder with the raw views
(view_N.pcd, camera frame, NaN for no return) and plant.json (T_base_tof per view, the
working volume box). Stages:

  merge                 views to the base frame (T_base_tof), drop non-finite points
  crop                  crop to the working volume box; soil = densest 4 mm bin of the
                        height histogram in the box's lowest 0.15 m; pot = circle fit
                        (Kasa, least squares) to the points 4-30 mm above the soil and
                        more than 40 mm from their median; drop points below soil + 6 mm,
                        and inside the pot radius + 12 mm, below soil + 22 mm except
                        within 30 mm of the pot axis (the stem base), as our crop does with
                        its default margins
  statistical_outliers  remove_statistical_outlier(nb_neighbors=10, std_ratio=1.0)
  segmentation          thesis: densest column of the x and y histograms (4 mm bins,
                        smoothed 1/2 1 1/2) is the stem (+-8 mm); DBSCAN(eps=8 mm,
                        min_points=1), i.e. Euclidean cluster extraction, splits the rest;
                        clusters of 25 points or more are leaves

Our crop also finds walls, fits the soil plane and a stem axis; this crop is the simpler
version a quick script would use (walls lie outside the simulated box).
Each plant runs --repeats times; its stage times are those of its fastest run; the median
over plants per stage is printed with the per-plant figures as one JSON object on stdout.

usage: open3d_thesis.py [--repeats R] INPUT_DIR
Set OMP_NUM_THREADS=1 for one thread (done here when unset).
"""
import argparse
import json
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

try:
    import numpy as np  # noqa: E402
    import open3d as o3d  # noqa: E402
except ImportError as e:  # reported to the caller as JSON
    print(json.dumps({"error": f"open3d not importable: {e}; apt-get install python3-open3d"}))
    sys.exit(2)

STAGES = ["merge", "crop", "statistical_outliers", "segmentation"]


def load_plant(folder):
    with open(os.path.join(folder, "plant.json")) as f:
        meta = json.load(f)
    views = []
    for k in range(len(meta["T_base_tof"])):
        path = os.path.join(folder, f"view_{k}.pcd")
        cloud = o3d.io.read_point_cloud(path, remove_nan_points=False, remove_infinite_points=False)
        if len(cloud.points) == 0:
            raise ValueError(f"{path}: no points read; is it a PCD with x y z fields?")
        views.append(cloud)
    poses = [np.asarray(T, dtype=np.float64) for T in meta["T_base_tof"]]
    return views, poses, meta


def densest_bin(values, lo, bin_m):
    hi = values.max() if values.size else lo
    bins = max(1, int((hi - lo) / bin_m) + 1)
    h = np.bincount(np.minimum(((values - lo) / bin_m).astype(np.int64), bins - 1), minlength=bins).astype(float)
    smooth = h.copy()
    smooth[1:] += 0.5 * h[:-1]
    smooth[:-1] += 0.5 * h[1:]
    return lo + (int(np.argmax(smooth)) + 0.5) * bin_m


def run_once(views, poses, meta):
    t = {}
    t0 = time.perf_counter()
    merged = o3d.geometry.PointCloud()
    for cloud, T in zip(views, poses):
        c = o3d.geometry.PointCloud(cloud)
        c.remove_non_finite_points()
        c.transform(T)
        merged += c
    t1 = time.perf_counter()
    t["merge"] = t1 - t0

    box = o3d.geometry.AxisAlignedBoundingBox(np.asarray(meta["crop_min"]), np.asarray(meta["crop_max"]))
    inside = merged.crop(box)
    z = np.asarray(inside.points)[:, 2]
    zmin = meta["crop_min"][2]
    low = z[z < zmin + 0.15]
    soil = densest_bin(low, zmin, 0.004) if low.size else zmin
    xyz = np.asarray(inside.points)
    keep = z >= soil + 0.006
    band = xyz[(z > soil + 0.004) & (z < soil + 0.030)]
    if len(band) >= 10:
        ring = band[np.hypot(*(band[:, :2] - np.median(band[:, :2], axis=0)).T) > 0.04]
        if len(ring) >= 10:
            A = np.c_[ring[:, 0], ring[:, 1], np.ones(len(ring))]
            a, b, c = np.linalg.lstsq(A, ring[:, 0] ** 2 + ring[:, 1] ** 2, rcond=None)[0]
            centre = np.array([a / 2, b / 2])
            radius = np.sqrt(max(0.0, c + centre @ centre))
            r = np.hypot(*(xyz[:, :2] - centre).T)
            keep &= ~((r < radius + 0.012) & (z < soil + 0.022) & (r > 0.030))
    plant = inside.select_by_index(np.flatnonzero(keep))
    t2 = time.perf_counter()
    t["crop"] = t2 - t1

    plant, _ = plant.remove_statistical_outlier(nb_neighbors=10, std_ratio=1.0)
    t3 = time.perf_counter()
    t["statistical_outliers"] = t3 - t2

    pts = np.asarray(plant.points)
    leaves = 0
    if len(pts) > 0:
        x0 = densest_bin(pts[:, 0], pts[:, 0].min(), 0.004)
        y0 = densest_bin(pts[:, 1], pts[:, 1].min(), 0.004)
        stem = (np.abs(pts[:, 0] - x0) <= 0.008) & (np.abs(pts[:, 1] - y0) <= 0.008)
        rest = plant.select_by_index(np.flatnonzero(~stem))
        labels = np.asarray(rest.cluster_dbscan(eps=0.008, min_points=1))
        if labels.size:
            sizes = np.bincount(labels[labels >= 0])
            leaves = int((sizes >= 25).sum())
    t4 = time.perf_counter()
    t["segmentation"] = t4 - t3
    t["total"] = t4 - t0
    return t, leaves, len(pts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input_dir")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    folders = sorted(d for d in os.listdir(args.input_dir) if os.path.isfile(os.path.join(args.input_dir, d, "plant.json")))
    if not folders:
        print(json.dumps({"error": f"no plant folders with plant.json under {args.input_dir}"}))
        return 2
    plants = []
    for name in folders:
        views, poses, meta = load_plant(os.path.join(args.input_dir, name))
        best = None
        for _ in range(max(1, args.repeats)):
            t, leaves, kept = run_once(views, poses, meta)
            if best is None or t["total"] < best[0]["total"]:
                best = (t, leaves, kept)
        t, leaves, kept = best
        plants.append({"name": name, "stages_ms": {k: v * 1e3 for k, v in t.items()}, "leaves": leaves,
                       "points_kept": kept})
    median = {k: float(np.median([p["stages_ms"][k] for p in plants])) for k in STAGES + ["total"]}
    print(json.dumps({"open3d_version": o3d.__version__, "threads": os.environ.get("OMP_NUM_THREADS"),
                      "repeats": args.repeats, "median_ms": median, "plants": plants}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
