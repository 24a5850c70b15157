#!/usr/bin/env bash
# wbsph's side of the radial dam break's work-precision diagram (issue 24): `wbsph run
# radial-dam-break` on N x N lattices, one thread, Euler, HLL, CFL 0.5, cubic spline, kernel
# weights, for sph-hu at l = 1.3 dx (the default), 1 dx and 0.9 dx (the smallest that stays
# accurate: at 0.8 dx the error stalls near 0.45 m^3 from 100^2 on), and sph at 1.3 dx.
# Prints scheme, l/dx, N, steps, the steps' seconds (loop_seconds), the run's wall seconds
# (set-up, the 4000-cell radial reference and output included) and the depth error
# depth_l1 against that reference. wbsph_radial.txt beside it is its output.
#
#   cargo build --release --bin wbsph; data/reference/clawpack/wbsph_radial.sh [WBSPH]
set -euo pipefail
wbsph=${1:-target/release/wbsph}
out=$(mktemp -d)
echo "scheme  l/dx  N    steps  loop_seconds  wall_seconds  depth_l1"
for config in "sph-hu 1.3" "sph-hu 1" "sph-hu 0.9" "sph 1.3"; do
    set -- $config
    for n in 50 100 200 400; do
        "$wbsph" run radial-dam-break --scheme "$1" --smoothing-ratio "$2" \
            --particles "${n}x${n}" --out "$out/run" --quiet > /dev/null
        python3 -c "
import json
d = json.load(open('$out/run/summary.json'))
print(f\"$1  $2  $n  {d['steps']:5d}  {d['loop_seconds']:12.3f}  {d['wall_seconds']:12.3f}  {d['depth_l1']:.4e}\")"
    done
done
rm -rf "$out"
