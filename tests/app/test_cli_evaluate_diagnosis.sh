#!/usr/bin/env bash
# phenoarm-cli train --sessions and evaluate-diagnosis end to end: a few simulated plants are
# scanned on two days (simulate twice with the same seeds), processed and their top leaves
# imaged against melfa-sim; an ELISA table is written from their truth; a model is trained from
# the sessions with those labels (and with --labels truth), the sessions are diagnosed, and the
# per-plant calls (both days combined) are compared with the ELISA: from the traits.json blocks
# and by running the model, which must agree, with the combination recomputed here from the
# per-leaf probabilities. Also image folders with --model, --threshold, stats --labels with an
# OD405 table, and bad input.
# Usage: test_cli_evaluate_diagnosis.sh PHENOARM_CLI MELFA_SIM
set -euo pipefail
cli="$1"
melfa_sim="$2"
# shellcheck source=melfa_sim_fixture.sh
source "$(dirname "$0")/melfa_sim_fixture.sh"
# expect CODE TEXT CMD...: CMD exits with CODE and says TEXT (stdout or stderr).
expect() {
  local want="$1" text="$2"; shift 2
  set +e
  "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"; local code=$?
  set -e
  [ "$code" -eq "$want" ] || fail "$* exited $code, expected $want: $(cat "$tmp/out.txt" "$tmp/err.txt")"
  grep -q -- "$text" "$tmp/out.txt" "$tmp/err.txt" || fail "$* did not say '$text': $(cat "$tmp/out.txt" "$tmp/err.txt")"
}

# Plants SIM-6, SIM-7 (infected) and SIM-13, SIM-14 (healthy; simulate names plant seed S
# SIM-S, checked below), two per class so that the 2-fold cross-validation by plant has both
# classes in every training part; seeds whose top leaves the arm reaches and whose images hold
# a full texture window (seeds 8 and 12 have no reachable leaf). Day 2 images the leaves with
# another appearance seed, so the two days' images differ.
plant_seeds=(6 7 13 14)
plants=${#plant_seeds[@]}
for seed in "${plant_seeds[@]}"; do
  "$cli" simulate --out "$tmp/s" --count 1 --seed "$seed" --created 2026-12-14T10:00:00Z \
    >> "$tmp/day1.txt" 2> /dev/null || fail "simulate day 1, seed $seed failed"
  "$cli" simulate --out "$tmp/s" --count 1 --seed "$seed" --created 2026-12-15T10:00:00Z \
    >> "$tmp/day2.txt" 2> /dev/null || fail "simulate day 2, seed $seed failed"
done
mapfile -t day1 < "$tmp/day1.txt"
mapfile -t day2 < "$tmp/day2.txt"
sessions=("${day1[@]}" "${day2[@]}")
[ "${#sessions[@]}" -eq $((2 * plants)) ] || fail "expected $((2 * plants)) sessions"
"$cli" process "${sessions[@]}" > /dev/null 2>&1 || fail "process failed"
start_sim --time-scale 100  # the later --time-scale wins: arm moves are not under test here
for s in "${day1[@]}"; do
  "$cli" image-leaves "$s" --arm "127.0.0.1:$port" --settle-ms 0 --seed 1 > /dev/null 2>&1 ||
    fail "image-leaves $s failed"
done
for s in "${day2[@]}"; do
  "$cli" image-leaves "$s" --arm "127.0.0.1:$port" --settle-ms 0 --seed 2 > /dev/null 2>&1 ||
    fail "image-leaves $s failed"
done

# The ELISA table from the truth: infected plants read 0.84 and 0.88 (two wells, mean 0.86),
# except the first infected plant, whose wells 0.19 and 0.21 average to the threshold 0.20 and
# so count as infected; healthy plants 0.06 and 0.08. E-ONLY was tested but not scanned.
# elisa_partial.csv leaves SIM-6 out, in the ';' and decimal-comma style of a European reader.
/usr/bin/python3 - "$tmp" "${day1[@]}" <<'PY' || fail "cannot write the ELISA tables"
import json, os, sys
tmp, sessions = sys.argv[1], sys.argv[2:]
rows, truth, boundary = [], {}, None
for s in sessions:
    plant = json.load(open(os.path.join(s, "session.json")))["plant"]["id"]
    infected = json.load(open(os.path.join(s, "truth", "truth.json")))["plant"]["infected"]
    truth[plant] = infected
    if infected and boundary is None:
        boundary = plant
        wells = (0.19, 0.21)
    else:
        wells = (0.84, 0.88) if infected else (0.06, 0.08)
    rows += [(plant, w) for w in wells]
rows.append(("E-ONLY", 0.5))
with open(os.path.join(tmp, "elisa.csv"), "w") as f:
    f.write("well,Plant_ID,OD405\n")
    for i, (p, w) in enumerate(rows):
        f.write("A%d,%s,%.2f\n" % (i + 1, p, w))
with open(os.path.join(tmp, "elisa_partial.csv"), "w") as f:
    f.write("plant;od_405\n")
    for p, w in rows:
        if p != "SIM-6":
            f.write("%s;%s\n" % (p, ("%.2f" % w).replace(".", ",")))
with open(os.path.join(tmp, "truth.txt"), "w") as f:
    for p in sorted(truth):
        f.write("%s %s\n" % (p, "infected" if truth[p] else "healthy"))
with open(os.path.join(tmp, "boundary.txt"), "w") as f:
    f.write(boundary or "")
PY
[ "$(grep -c " infected" "$tmp/truth.txt")" -eq 2 ] || fail "seeds ${plant_seeds[*]} should hold 2 infected plants: $(cat "$tmp/truth.txt")"
[ "$(grep -c " healthy" "$tmp/truth.txt")" -eq 2 ] || fail "seeds ${plant_seeds[*]} should hold 2 healthy plants: $(cat "$tmp/truth.txt")"
boundary=$(cat "$tmp/boundary.txt")
# The diagnosis images per class: two days of each plant's images (image-leaves takes 1..2).
/usr/bin/python3 - "${sessions[@]}" > "$tmp/per_class.txt" <<'PY'
import json, os, sys
n = {False: 0, True: 0}
for s in sys.argv[1:]:
    images = [e for e in json.load(open(os.path.join(s, "session.json")))["images"] if e["purpose"] == "diagnosis"]
    n[json.load(open(os.path.join(s, "truth", "truth.json")))["plant"]["infected"]] += len(images)
print(n[False], n[True])
PY
read -r n_healthy n_infected < "$tmp/per_class.txt"

# Evaluating before any diagnosis: each session is listed as not diagnosed, exit 1.
expect 1 "not diagnosed yet" "$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" "$tmp/s"

# Training from the sessions with the ELISA labels: every image of both days is used.
"$cli" train --sessions "$tmp/s" --labels "$tmp/elisa.csv" --out "$tmp/model.json" --folds 2 \
  > "$tmp/train.txt" || fail "train --sessions failed: $(cat "$tmp/train.txt")"
cat "$tmp/train.txt"
grep -q "healthy: $n_healthy images," "$tmp/train.txt" || fail "expected $n_healthy healthy images"
grep -q "infected: $n_infected images," "$tmp/train.txt" || fail "expected $n_infected infected images"
grep -q "skipped sessions: 0" "$tmp/train.txt" || fail "no session should be skipped"
grep -q "$((2 * plants + 1)) wells of $((plants + 1)) plants, $plants with repeated wells averaged" \
  "$tmp/train.txt" || fail "train does not say the repeated wells were averaged"
grep -q "Cross-validation (2 folds, by plant)" "$tmp/train.txt" || fail "cross-validation not grouped by plant"
grep -q '"schema_version": 1' "$tmp/model.json" || fail "model file has no schema_version 1"
# The truth labels agree with the ELISA calls (the table was written from them): same classes.
"$cli" train --sessions "${sessions[@]}" --labels truth --out "$tmp/model_truth.json" --folds 2 \
  > "$tmp/train_truth.txt" || fail "train --labels truth failed: $(cat "$tmp/train_truth.txt")"
grep -q "healthy: $n_healthy images" "$tmp/train_truth.txt" || fail "--labels truth: healthy count differs"
grep -q "infected: $n_infected images" "$tmp/train_truth.txt" || fail "--labels truth: infected count differs"
# Without SIM-6 in the table its two sessions are skipped and named.
expect 0 "skipped sessions: 2" "$cli" train --sessions "$tmp/s" --labels "$tmp/elisa_partial.csv" \
  --out "$tmp/model_partial.json" --folds 2
grep -q "plant SIM-6 is not in" "$tmp/out.txt" || fail "skipped sessions not listed with the reason"

# Diagnose (writes the traits.json blocks), then evaluate from them.
"$cli" diagnose --model "$tmp/model.json" "$tmp/s" > /dev/null || fail "diagnose failed"
"$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" "$tmp/s" --csv "$tmp/eval.csv" > "$tmp/eval.txt" ||
  fail "evaluate-diagnosis failed: $(cat "$tmp/eval.txt")"
cat "$tmp/eval.txt"
grep -q "$((2 * plants + 1)) wells of $((plants + 1)) plants" "$tmp/eval.txt" || fail "ELISA wells/plants miscounted"
grep -q "Repeated wells averaged: $plants plants" "$tmp/eval.txt" || fail "repeated wells not reported"
grep -q "Plants with an ELISA result but no call: 1 (E-ONLY)" "$tmp/eval.txt" || fail "E-ONLY not listed"
grep -q "Plants diagnosed but missing from the ELISA table: 0" "$tmp/eval.txt" || fail "no plant should miss its ELISA"

# The per-plant table against an independent computation: truth from truth.json (the boundary
# plant infected), sessions 2, p_infected the renormalised geometric mean of all per_leaf
# probabilities of both days' traits.json, the call by the 0.1 margin; and the printed matrix
# recounted from the table.
/usr/bin/python3 - "$tmp" "${sessions[@]}" <<'PY' || fail "per-plant table wrong"
import csv, json, math, os, sys
tmp, sessions = sys.argv[1], sys.argv[2:]
truth = dict(l.split() for l in open(os.path.join(tmp, "truth.txt")))
leaves = {}
for s in sessions:
    plant = json.load(open(os.path.join(s, "session.json")))["plant"]["id"]
    d = json.load(open(os.path.join(s, "results", "traits.json")))["diagnosis"]
    leaves.setdefault(plant, []).extend(l["probability"] for l in d["per_leaf"] if l["probability"] is not None)
rows = {r["plant_id"]: r for r in csv.DictReader(open(os.path.join(tmp, "eval.csv")))}
assert set(rows) == set(truth) | {"E-ONLY"}, rows.keys()
assert rows["E-ONLY"]["call"] == "" and rows["E-ONLY"]["truth"] == "infected", rows["E-ONLY"]
count = {"TP": 0, "FP": 0, "TN": 0, "FN": 0}
for plant, ps in leaves.items():
    r = rows[plant]
    assert r["truth"] == truth[plant], (plant, r, truth[plant])
    assert r["sessions"] == "2" and int(r["images"]) == len(ps), r
    lp = sum(math.log(max(p, 1e-300)) for p in ps) / len(ps)
    lq = sum(math.log(max(1 - p, 1e-300)) for p in ps) / len(ps)
    p = 1 / (1 + math.exp(lq - lp))
    assert abs(float(r["p_infected"]) - p) < 1e-5, (plant, r["p_infected"], p)
    call = "positive" if p > 0.6 else "negative" if p < 0.4 else "uncertain"
    assert r["call"] == call, (plant, r["call"], call)
    if call != "uncertain":
        count[("T" if (call == "positive") == (truth[plant] == "infected") else "F") +
              ("P" if call == "positive" else "N")] += 1
printed = open(os.path.join(tmp, "eval.txt")).read()
want = "TP %(TP)d FP %(FP)d TN %(TN)d FN %(FN)d" % count
assert want in printed, (want, printed)
PY
# Trained and evaluated on the same sessions, so the calls should nearly all be right: 75 %
# still allows one miss in 4 decided plants; swapped labels or a broken combination give ~0 %.
acc=$(sed -n 's/^Accuracy \([0-9.]*\) %.*/\1/p' "$tmp/eval.txt")
echo "per-plant accuracy against the ELISA (training sessions): $acc %"
awk -v a="$acc" 'BEGIN { exit !(a >= 75) }' || fail "accuracy $acc % < 75 %"

# Running the model instead of reading the blocks gives the same table (nothing is written).
cp "${day1[0]}/results/traits.json" "$tmp/traits_before.json"
"$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" --model "$tmp/model.json" "${sessions[@]}" \
  --csv "$tmp/eval_model.csv" > /dev/null || fail "evaluate-diagnosis --model failed"
cmp -s "$tmp/eval.csv" "$tmp/eval_model.csv" || fail "--model table differs: $(diff "$tmp/eval.csv" "$tmp/eval_model.csv")"
cmp -s "${day1[0]}/results/traits.json" "$tmp/traits_before.json" || fail "evaluate-diagnosis --model wrote traits.json"

# The partial table (';', decimal commas): SIM-6 is diagnosed but not in it.
expect 0 "missing from the ELISA table: 1 (SIM-6)" \
  "$cli" evaluate-diagnosis --elisa "$tmp/elisa_partial.csv" "$tmp/s"
grep -q "decimal comma" "$tmp/out.txt" || fail "decimal comma not reported"
# At --threshold 0.21 the boundary plant (mean 0.20) is healthy.
"$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" --threshold 0.21 "$tmp/s" --csv "$tmp/eval21.csv" > /dev/null ||
  fail "evaluate-diagnosis --threshold failed"
grep -q "^$boundary,0.2,healthy," "$tmp/eval21.csv" || fail "boundary plant $boundary not healthy at 0.21: $(cat "$tmp/eval21.csv")"
grep -q "^$boundary,0.2,infected," "$tmp/eval.csv" || fail "boundary plant $boundary not infected at 0.20"

# Image folders with --model: plants from the file names, their days combined. Plant ids
# S13P000.. of simulate-leaves: the ELISA lists each as its folder says, plus one unknown.
"$cli" simulate-leaves --out "$tmp/leaves" --count 1 --leaves 1 --days 2 --seed 13 --severity 0.6 > /dev/null ||
  fail "simulate-leaves failed"
{
  echo "sample,OD405"
  for f in "$tmp"/leaves/healthy/*; do echo "$(basename "$f" | cut -d_ -f1),0.05"; done
  for f in "$tmp"/leaves/infected/*; do echo "$(basename "$f" | cut -d_ -f1),0.9"; done
} > "$tmp/elisa_leaves.csv"
expect 0 "sessions, 4 leaf images used" \
  "$cli" evaluate-diagnosis --elisa "$tmp/elisa_leaves.csv" --model "$tmp/model.json" "$tmp/leaves" --csv "$tmp/eval_leaves.csv"
[ "$(awk -F, 'NR > 1 && $7 == 2' "$tmp/eval_leaves.csv" | wc -l)" -eq 2 ] ||
  fail "each of the 2 leaf-folder plants should combine its 2 days: $(cat "$tmp/eval_leaves.csv")"

# stats --labels takes the OD405 table too.
"$cli" export --csv "$tmp/traits.csv" "${sessions[@]}" > /dev/null 2>&1 || fail "export failed"
set +e
"$cli" stats --csv "$tmp/traits.csv" --labels "$tmp/elisa.csv" > "$tmp/stats.txt" 2>&1
set -e
grep -q "infection from labels" "$tmp/stats.txt" || fail "stats did not use the OD405 labels: $(cat "$tmp/stats.txt")"
grep -q "0 without an infection status" "$tmp/stats.txt" || fail "stats left rows unlabelled: $(cat "$tmp/stats.txt")"

# Bad input: exit 2 with a message that says what is wrong and where.
printf 'plant_id,od405\nP1,0.3\nP2,\n' > "$tmp/blank.csv"
printf 'plant_id,infected\nSIM-1,1\n' > "$tmp/labels.csv"
: > "$tmp/empty.csv"
expect 2 "blank.csv line 3: the OD405 of plant P2 is empty" "$cli" evaluate-diagnosis --elisa "$tmp/blank.csv" "$tmp/s"
expect 2 "empty" "$cli" evaluate-diagnosis --elisa "$tmp/empty.csv" "$tmp/s"
expect 2 "no OD405 column" "$cli" evaluate-diagnosis --elisa "$tmp/labels.csv" "$tmp/s"
expect 2 "--elisa" "$cli" evaluate-diagnosis "$tmp/s"
expect 2 "--model" "$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" "$tmp/leaves"
expect 2 "--threshold" "$cli" evaluate-diagnosis --elisa "$tmp/elisa.csv" --threshold high "$tmp/s"
expect 2 "line 3" "$cli" train --sessions "$tmp/s" --labels "$tmp/blank.csv" --out "$tmp/m2.json"
expect 2 "--labels" "$cli" train --sessions "$tmp/s" --out "$tmp/m2.json"
expect 2 "--threshold" "$cli" train --sessions "$tmp/s" --labels truth --threshold 0.3 --out "$tmp/m2.json"
expect 2 "not both" "$cli" train --sessions "$tmp/s" --images "$tmp/leaves" --labels truth --out "$tmp/m2.json"
[ ! -e "$tmp/m2.json" ] || fail "a refused training wrote a model"
echo "cli evaluate-diagnosis: OK"
