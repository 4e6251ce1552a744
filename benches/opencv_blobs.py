"""OpenCV reference detectors on the frames saved by `beerpong detect-eval --frames DIR`.

A benchmark reference only: OpenCV is never a dependency of the crate. Both
OpenCV pipelines see the same HSV mask as the Rust detector (same thresholds,
OpenCV's own cvtColor + inRange), and are timed from the RGB frame, like the
Rust one:
  - SimpleBlobDetector on the mask (what the seed report used);
  - connectedComponentsWithStats on the mask plus an area filter (the fair
    fast baseline).
Prints one JSON object per pipeline.
Usage: python opencv_blobs.py DIR [REPEATS]
"""
import json
import sys
import time

import cv2
import numpy as np

LOWER = np.array([15, 120, 60], np.uint8)
UPPER = np.array([35, 255, 255], np.uint8)
MIN_AREA = 8

cv2.setNumThreads(1)


def sbd():
    p = cv2.SimpleBlobDetector_Params()
    p.filterByColor = True
    p.blobColor = 255
    p.filterByArea = True
    p.minArea = MIN_AREA
    p.maxArea = 20000
    p.filterByCircularity = True
    p.minCircularity = 0.7
    p.filterByInertia = True
    p.minInertiaRatio = 0.6
    p.filterByConvexity = False
    return cv2.SimpleBlobDetector_create(p)


DET = sbd()


def run_sbd(rgb):
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    mask = cv2.inRange(hsv, LOWER, UPPER)
    return [kp.pt for kp in DET.detect(mask)]


def run_cc(rgb):
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    mask = cv2.inRange(hsv, LOWER, UPPER)
    n, _, stats, cents = cv2.connectedComponentsWithStats(mask, connectivity=8)
    # OpenCV centroids are pixel indices; +0.5 puts them in continuous coordinates.
    return [(c[0] + 0.5, c[1] + 0.5) for i, c in enumerate(cents) if i > 0 and stats[i, cv2.CC_STAT_AREA] >= MIN_AREA]


def sbd_continuous(rgb):
    # SimpleBlobDetector reports contour-moment centres in pixel-index units.
    return [(x + 0.5, y + 0.5) for x, y in run_sbd(rgb)]


def evaluate(name, fn, frames, repeats):
    times, errs = [], []
    missed = fps = 0
    for rgb, truths in frames:
        pts = fn(rgb)
        t0 = time.perf_counter()
        for _ in range(repeats):
            pts = fn(rgb)
        times.append((time.perf_counter() - t0) * 1e3 / repeats)
        used = [False] * len(pts)
        for tx, ty in truths:
            best = None
            for k, (x, y) in enumerate(pts):
                e = ((x - tx) ** 2 + (y - ty) ** 2) ** 0.5
                if not used[k] and e < 5.0 and (best is None or e < best[1]):
                    best = (k, e)
            if best is None:
                missed += 1
            else:
                used[best[0]] = True
                errs.append(best[1])
        fps += used.count(False)
    times.sort()
    errs.sort()
    return {
        "detector": name,
        "frames": len(frames),
        "median_ms": times[len(times) // 2],
        "mean_ms": sum(times) / len(times),
        "missed": missed,
        "false_positives": fps,
        "median_err_px": errs[len(errs) // 2] if errs else None,
        "worst_err_px": errs[-1] if errs else None,
    }


def main():
    d = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    frames = []
    with open(f"{d}/truth.jsonl") as f:
        for line in f:
            t = json.loads(line)
            bgr = cv2.imread(f"{d}/{t['file']}", cv2.IMREAD_COLOR)
            frames.append((cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), t["centroids_px"]))
    print(json.dumps(evaluate("opencv SimpleBlobDetector on the HSV mask", sbd_continuous, frames, repeats)))
    print(json.dumps(evaluate("opencv inRange + connectedComponentsWithStats", run_cc, frames, repeats)))
    print(json.dumps({"opencv": cv2.__version__}))


if __name__ == "__main__":
    main()
