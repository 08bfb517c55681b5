#!/usr/bin/env bash
# Runs per converged series, load-guided search against bisection, on the
# testing executor's synthetic law (docs/studies.md "Fewer runs per limit"):
#   1. Table 3's Cases A, B and C as three studies in one database, in order
#      (B and C are guided by A's runs on the same wall);
#   2. a ballistic-limit curve: velocity searches for six projectile masses
#      on one wall (each series guided by the others' runs);
#   3. Figure 7: one series per wall, so nothing to guide by (no change).
#
#   bench/search_runs.sh [WHIPPLE_BINARY]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/whipple}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

studies="$here/templates/studies"
curve() {  # $1: search method
  cat <<EOF
study:
  name: limit-curve
  scenario: $here/templates/paper/wall.yaml
  search_method: $1
  series:
    - name: curve
      wall_type: 1
      wall_thickness: 16 mm
      projectile_mass: [0.04 g/cm, 0.06 g/cm, 0.08 g/cm, 0.11 g/cm, 0.15 g/cm, 0.2 g/cm]
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [1.5 km/s, 6.0 km/s]
        tolerance: 0.05 km/s
        bounds: [1.0 km/s, 10.0 km/s]
EOF
}
with_method() {  # $1: study file, $2: method → a copy with search_method set
  local out="$work/$(basename "$1" .yaml)-$2.yaml"
  sed "s|^  scenario: ../paper/wall.yaml|  scenario: $here/templates/paper/wall.yaml\n  search_method: $2|" "$1" > "$out"
  echo "$out"
}
runs_per_series() {  # $1: database
  sqlite3 "$1" "SELECT st.name || ' ' || se.key, count(r.id) FROM series se JOIN studies st ON st.id = se.study_id
                JOIN runs r ON r.series_id = se.id WHERE r.state = 'completed' GROUP BY se.id ORDER BY se.id;"
}

for method in bisection guided; do
  db="$work/$method.db"
  for c in a b c; do
    "$bin" run "$(with_method "$studies/table3_case_$c.yaml" $method)" --db "$db" --executor fake -q > /dev/null
  done
  curve $method > "$work/curve-$method.yaml"
  "$bin" run "$work/curve-$method.yaml" --db "$db" --executor fake -q > /dev/null
  "$bin" run "$(with_method "$studies/figure7.yaml" $method)" --db "$db" --executor fake -q > /dev/null
  runs_per_series "$db" > "$work/$method.txt"
done
echo "series | runs, bisection | runs, guided"
paste -d'|' "$work/bisection.txt" "$work/guided.txt" | awk -F'|' '
  { split($1, a, "|"); printf "%s | %s | %s\n", $1, $2, $4; b += $2; g += $4;
    s = $1; sub(/ .*/, "", s); sb[s] += $2; sg[s] += $4 }
  END { for (k in sb) printf "total %s | %d | %d (%.0f %% fewer)\n", k, sb[k], sg[k], 100 * (1 - sg[k] / sb[k]);
        printf "total | %d | %d (%.0f %% fewer)\n", b, g, 100 * (1 - g / b) }'
