#!/usr/bin/env python3
"""Under which stress triaxiality a Whipple shot's rear wall accrues its damage
(docs/whipple.md "At default, on Hong's constants").

Reads the VTK frames of one `whipple simulate` run directory (no numpy
needed). For each wall particle (body 2) within RADIUS mm of the axis, the
growth of its damage D between two frames is booked under the triaxiality
sigma* = -P / sigma_vm of the pair of frames' mean pressure and von Mises
stress (P positive in compression, as in the frames). Prints the share of
the whole growth in each band of sigma*, and the whole growth (in units of
one failed particle). Frames are a few microseconds apart, so a particle's
sigma* within an interval is its mean, not its history: the bands are a
diagnostic, not a measurement of the fracture path.

    python3 bench/whipple/damage_by_triaxiality.py RUN_DIR [RADIUS mm, default 3]
"""
import glob
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from axis_column import read_frame  # noqa: E402

# Bands of sigma*: the Johnson-Cook fits of docs/materials.md are fitted
# between about -0.33 and 1, so the outer bands are extrapolation.
EDGES = [-1e9, -1.0, -0.33, 0.0, 0.33, 0.67, 1.0, 1e9]
WALL = 2


def wall_state(frame, radius):
    out = {}
    for i in range(frame['n']):
        if frame['body'][i] == WALL and frame['points'][3 * i] < radius:
            out[frame['id'][i]] = (frame['damage'][i], frame['pressure'][i], frame['von_mises'][i])
    return out


def main():
    run = sys.argv[1]
    radius = (float(sys.argv[2]) if len(sys.argv) > 2 else 3.0) * 1e-3
    growth = [0.0] * (len(EDGES) - 1)
    paths = sorted(glob.glob(os.path.join(run, 'frames', '*.vtu')))
    if len(paths) < 2:
        sys.exit('%s: fewer than two frames under frames/' % run)
    before = None
    for path in paths:
        now = wall_state(read_frame(path), radius)
        if before is not None:
            for pid, (d, p, vm) in now.items():
                if pid not in before or d <= before[pid][0]:
                    continue
                d0, p0, vm0 = before[pid]
                triaxiality = -0.5 * (p + p0) / max(0.5 * (vm + vm0), 1.0)
                for b in range(len(growth)):
                    if EDGES[b] <= triaxiality < EDGES[b + 1]:
                        growth[b] += min(d, 1.0) - d0
        before = now
    total = sum(growth) or 1.0

    def label(x):
        return '-inf' if x < -1e8 else ('inf' if x > 1e8 else '%g' % x)

    print(os.path.basename(os.path.normpath(run)))
    for b, g in enumerate(growth):
        print('  sigma* in [%5s, %5s): %5.1f %%' % (label(EDGES[b]), label(EDGES[b + 1]), 100 * g / total))
    print('  damage growth: %.1f' % sum(growth))


if __name__ == '__main__':
    main()
