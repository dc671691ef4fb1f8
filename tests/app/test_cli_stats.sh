#!/usr/bin/env bash
# phenoarm-cli stats on a hand-made exported table: both tables printed, the known infection
# effect recovered, and bad input refused with a message. Usage: test_cli_stats.sh PHENOARM_CLI
set -euo pipefail
cli="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 8 plants x 4 daily sessions (2026-11-29 .. 2026-12-02, across a month end), plants P0-P3
# infected. log(stem height) = log(30) + 0.1 day - 0.2 infected +/- 0.02, the sign alternating
# so that within every day and arm the deviations cancel: the fit recovers -0.2 exactly.
header="session_id,plant_id,batch,treatment,days_after_inoculation,created_utc,level,leaf_index,leaf_count,stem_height_mm,plant_height_mm,stem_diameter_mm,leaf_length_mm,leaf_width_mm,leaf_area_mm2,leaf_inclination_deg,leaf_azimuth_deg,leaf_points"
dates=(2026-11-29 2026-11-30 2026-12-01 2026-12-02)
{
  echo "$header"
  for p in 0 1 2 3 4 5 6 7; do
    inf=$(( p < 4 ? 1 : 0 ))
    treat=$([ "$inf" -eq 1 ] && echo inoculated || echo mock)
    for d in 0 1 2 3; do
      h=$(awk -v d="$d" -v i="$inf" -v s=$(( (p + d) % 2 ? 1 : -1 )) \
            'BEGIN { printf "%.6f", 30 * exp(0.1 * d - 0.2 * i + 0.02 * s) }')
      echo "s${p}_${d},P$p,B1,$treat,,${dates[$d]}T09:00:00Z,plant,,1,$h,,,,,,,,"
      echo "s${p}_${d},P$p,B1,$treat,,${dates[$d]}T09:00:00Z,leaf,1,,,,,$h,,,,,10"
    done
  done
} > "$tmp/traits.csv"
{
  echo "plant_id,infected"
  for p in 0 1 2 3 4 5 6 7; do echo "P$p,$(( p < 4 ? 1 : 0 ))"; done
} > "$tmp/elisa.csv"

"$cli" stats --csv "$tmp/traits.csv" --labels "$tmp/elisa.csv" > "$tmp/out.txt" ||
  fail "stats failed: $(cat "$tmp/out.txt")"
grep -q "^B1 *inoculated *16 *0 " "$tmp/out.txt" || fail "no statistics row for B1 inoculated with n = 16"
grep -q "^B1 *mock *16 *0 " "$tmp/out.txt" || fail "no statistics row for B1 mock with n = 16"
grep -q "32 observations, df_resid 29" "$tmp/out.txt" || fail "effect test not on 32 observations"
awk '$1 == "infected" && NF >= 7 { found = 1; if ($2 < -0.2001 || $2 > -0.1999) exit 1 }
     END { if (!found) exit 1 }' "$tmp/out.txt" || fail "infected coefficient is not -0.2: $(grep ^infected "$tmp/out.txt")"
awk '$1 == "days" && NF >= 7 { found = 1; if ($2 < 0.0999 || $2 > 0.1001) exit 1 }
     END { if (!found) exit 1 }' "$tmp/out.txt" || fail "days coefficient is not 0.1 (month end?): $(grep ^days "$tmp/out.txt")"
grep -q "F test per effect" "$tmp/out.txt" || fail "no per-effect F table"

# Leaf length with the histogram.
"$cli" stats --csv "$tmp/traits.csv" --labels "$tmp/elisa.csv" --trait leaf_length --bins 4 --histogram \
  > "$tmp/leaf.txt" || fail "leaf_length stats failed"
grep -q "Histogram, batch B1, treatment mock" "$tmp/leaf.txt" || fail "no histogram printed"

# No labels and no diagnosis column: statistics printed, effect test refused with exit 1.
set +e
"$cli" stats --csv "$tmp/traits.csv" > "$tmp/nolab.txt" 2> "$tmp/nolab.err"; code=$?
set -e
[ "$code" -eq 1 ] || fail "stats without labels should exit 1, got $code"
grep -q -- "--labels" "$tmp/nolab.err" || fail "the message does not say to pass --labels"
grep -q "^B1 *mock" "$tmp/nolab.txt" || fail "statistics missing without labels"

# A table with the two diagnosis columns appended by hand: the plant rows' calls
# match the ELISA labels, so without labels the same effect is found. Each leaf row carries
# the opposite call: a leaf image's call must not override the session's.
awk -F, -v OFS=, 'NR == 1 { print $0, "diagnosis_call", "infected_probability"; next }
  { inf = substr($2, 2) + 0 < 4; if ($7 == "leaf") inf = !inf
    print $0, (inf ? "positive" : "negative"), (inf ? "0.900" : "0.100") }' \
  "$tmp/traits.csv" > "$tmp/diagnosed.csv"
"$cli" stats --csv "$tmp/diagnosed.csv" > "$tmp/diag.txt" ||
  fail "stats on the diagnosed table without labels failed: $(cat "$tmp/diag.txt")"
grep -q "32 observations, df_resid 29" "$tmp/diag.txt" || fail "diagnosed table: effect test not on 32 observations"
awk '$1 == "infected" && NF >= 7 { found = 1; if ($2 < -0.2001 || $2 > -0.1999) exit 1 }
     END { if (!found) exit 1 }' "$tmp/diag.txt" ||
  fail "diagnosed table: infected coefficient is not -0.2: $(grep ^infected "$tmp/diag.txt")"

# All healthy: the infected effect cannot be estimated, and the message says so.
sed 's/,1$/,0/' "$tmp/elisa.csv" > "$tmp/healthy.csv"
set +e
"$cli" stats --csv "$tmp/traits.csv" --labels "$tmp/healthy.csv" > /dev/null 2> "$tmp/healthy.err"; code=$?
set -e
[ "$code" -eq 1 ] || fail "all-healthy labels should exit 1, got $code"
grep -q "infected effect cannot be estimated" "$tmp/healthy.err" || fail "all-healthy message unclear"

# Bad input: exit code 2 with a message.
for args in "" "--csv $tmp/missing.csv" "--csv $tmp/traits.csv --trait height" \
            "--csv $tmp/traits.csv --labels $tmp/traits.csv"; do
  set +e
  # shellcheck disable=SC2086
  "$cli" stats $args > /dev/null 2> "$tmp/bad.err"; code=$?
  set -e
  [ "$code" -eq 2 ] || fail "stats $args should exit 2, got $code"
  [ -s "$tmp/bad.err" ] || fail "stats $args printed no message"
done
echo "stats CLI: OK"
