#!/usr/bin/env bash
# Runs per limit for real on Table 3's own wall: Cases B and C of
# templates/studies/table3_case_{b,c}.yaml (Type 1, 16 mm, the calibrated
# laminate) at RESOLUTION, after Case A, by bisection and by the load-guided
# search with its guided start, in two databases that start as copies of the
# Case A database CASE_A_DB (docs/studies.md "Fewer runs per limit"). The
# Case A database is the one bench/guided/verdict_stop.sh writes with the
# verdict-known stop (case_a_stop_true_RESOLUTION.db), so the series here
# carry the same extra settings and count as the same wall. Resumable.
#
#   bench/guided/calibrated.sh WORK_DIR CASE_A_DB [WHIPPLE_BINARY] [RESOLUTION]
#   METHODS=guided THREADS=2 bench/guided/calibrated.sh ...
#     one method only (default: both, side by side), threads per run
#     (default 1). Bisection from a bracket whose ends hold takes
#     ceil(log2(width / tolerance)) + 2 runs whatever the outcomes, so with
#     METHODS=guided its count is that budget.
set -euo pipefail
methods=${METHODS:-bisection guided}
threads=${THREADS:-1}
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?usage: calibrated.sh WORK_DIR CASE_A_DB [WHIPPLE_BINARY] [RESOLUTION]}
case_a=${2:?usage: calibrated.sh WORK_DIR CASE_A_DB [WHIPPLE_BINARY] [RESOLUTION]}
bin=${3:-$here/../../build/whipple}
resolution=${4:-coarse}
mkdir -p "$work"
scenario=$(cd "$here/../../templates/paper" && pwd)/wall.yaml
for m in $methods; do
  for c in b c; do
    out=$work/case_${c}_${m}_$resolution.yaml
    sed -e "s|scenario: .*|scenario: $scenario|" -e "s|resolution: .*|resolution: $resolution|" \
      -e "s|name: table3-case-$c|name: case-$c-$m|" \
      -e "s|sp_counts_as_failure: false|sp_counts_as_failure: false\n  search_method: $m|" \
      -e "s|set: {wall.laminate: gr_ep_calibrated}|set: {wall.laminate: gr_ep_calibrated, time.stop_on_perforation: true}|" \
      "$here/../../templates/studies/table3_case_$c.yaml" > "$out"
    grep -q "search_method: $m" "$out"
    grep -q "time.stop_on_perforation: true" "$out"
  done
done
# The methods side by side (each a chain B then C):
# runs per series do not depend on the machine's load, wall seconds do.
chain() {
  db=$work/$1_$resolution.db
  [ -f "$db" ] || sqlite3 "$case_a" ".backup '$db'"
  for c in b c; do
    /usr/bin/time -f "%e %U %S" -o "$work/case_${c}_$1_$resolution.time" \
      "$bin" run "$work/case_${c}_$1_$resolution.yaml" --db "$db" --runs-dir "$work/runs-$1" \
      --jobs 1 --threads-per-job "$threads" --quiet
  done
}
pids=()
for m in $methods; do chain "$m" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done
for m in $methods; do
  echo "== $m ($resolution)"
  sqlite3 "$work/${m}_$resolution.db" "SELECT st.name, count(r.id), sum(r.reused_from IS NULL), se.state, se.threshold
      FROM series se JOIN studies st ON st.id = se.study_id JOIN runs r ON r.series_id = se.id
      WHERE r.state = 'completed' GROUP BY se.id ORDER BY se.id;"
  sqlite3 "$work/${m}_$resolution.db" "SELECT st.name, r.seq, r.value, r.outcome, r.e_max, r.i_max, r.wall_seconds
      FROM runs r JOIN series se ON se.id = r.series_id JOIN studies st ON st.id = se.study_id
      WHERE r.state = 'completed' ORDER BY se.id, r.seq;"
done
