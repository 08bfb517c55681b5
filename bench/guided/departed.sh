#!/usr/bin/env bash
# Case A with and without remove_departed, one after the other in the same
# window (docs/wall_measurements.md "Departed debris"): the same series
# (case_a.yaml, case_a_departed.yaml) into two databases, then per run its
# value, outcome, Ê_max, steps, end time and wall seconds, and each
# series' threshold and Ê_max,b. Resumable: run it again after a kill.
#
#   bench/guided/departed.sh WORK_DIR [WHIPPLE_BINARY] [RESOLUTION]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?usage: departed.sh WORK_DIR [WHIPPLE_BINARY] [RESOLUTION]}
bin=${2:-$here/../../build/whipple}
resolution=${3:-coarse}
mkdir -p "$work"
scenario=$(cd "$here/../../templates/paper" && pwd)/wall.yaml
for f in case_a case_a_departed; do
  sed -e "s|scenario: .*|scenario: $scenario|" -e "s|resolution: .*|resolution: $resolution|" \
    "$here/$f.yaml" > "$work/${f}_$resolution.yaml"
done
for f in case_a case_a_departed; do
  start=$(date +%s)
  "$bin" run "$work/${f}_$resolution.yaml" --db "$work/${f}_$resolution.db" \
    --runs-dir "$work/runs-${f}_$resolution" --jobs 2 --threads-per-job 1 --quiet
  echo "== $f ($resolution): series wall time $(( $(date +%s) - start )) s (this invocation)"
  sqlite3 "$work/${f}_$resolution.db" \
    "SELECT printf('  threshold %.4f +- %.4f km/s, E_max,b %.4f +- %.4f MJ/m2', threshold / 1e3, threshold_uncertainty / 1e3, e_max_b / 1e6, e_max_b_uncertainty / 1e6) FROM series;"
  sqlite3 -separator ' ' "$work/${f}_$resolution.db" \
    "SELECT value, outcome, e_max, wall_seconds, result_path FROM runs WHERE state = 'completed' ORDER BY value;" |
  while read -r value outcome e_max wall path; do
    python3 - "$value" "$outcome" "$e_max" "$wall" "$path" <<'EOF'
import json, sys
value, outcome, e_max, wall, path = sys.argv[1:]
r = json.load(open(path))
print(f"  {float(value) / 1e3:.4f} km/s  {outcome:3s}  E_max {float(e_max) / 1e6:.4f} MJ/m2  "
      f"steps {r['steps']}  end {r['end_time_s'] * 1e6:.1f} us ({r['end_reason']})  {float(wall):.1f} s")
EOF
  done
done
