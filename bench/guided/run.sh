#!/usr/bin/env bash
# Runs per limit for real: Cases A, B and C at coarse on Type 1, 2 mm, by
# bisection and by the load-guided search with its guided start, in two
# databases that share Case A's runs (docs/studies.md "Fewer runs per
# limit"). Resumable: run it again after a kill.
#
#   bench/guided/run.sh WORK_DIR [WHIPPLE_BINARY]
#   METHODS=guided JOBS=1 THREADS=2 bench/guided/run.sh ...
#     one method only (default: both), the chains' --jobs / --threads-per-job
#     (default 2 / 1; runs per series do not depend on them)
set -euo pipefail
methods=${METHODS:-bisection guided}
jobs=${JOBS:-2} threads=${THREADS:-1}
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?usage: run.sh WORK_DIR [WHIPPLE_BINARY]}
bin=${2:-$here/../../build/whipple}
mkdir -p "$work"
scenario=$(cd "$here/../../templates/paper" && pwd)/wall.yaml
for m in $methods; do
  for c in b c; do
    sed -e "s/METHOD/$m/" -e "s|scenario: .*|scenario: $scenario|" "$here/case_$c.yaml" > "$work/case_${c}_$m.yaml"
  done
done
"$bin" run "$here/case_a.yaml" --db "$work/a.db" --runs-dir "$work/runs-a" --jobs 2 --threads-per-job 1 --quiet
# The two methods side by side (each a chain B then C); runs per series do
# not depend on the machine's load, wall seconds do.
chain() {
  [ -f "$work/$1.db" ] || cp "$work/a.db" "$work/$1.db"
  for c in b c; do
    "$bin" run "$work/case_${c}_$1.yaml" --db "$work/$1.db" --runs-dir "$work/runs-$1" --jobs "$jobs" --threads-per-job "$threads" --quiet
  done
}
pids=()
for m in $methods; do chain "$m" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done
for m in $methods; do
  echo "== $m"
  sqlite3 "$work/$m.db" "SELECT st.name, count(r.id), se.state, se.threshold FROM series se JOIN studies st ON st.id = se.study_id
                        JOIN runs r ON r.series_id = se.id WHERE r.state = 'completed' GROUP BY se.id ORDER BY se.id;"
done
