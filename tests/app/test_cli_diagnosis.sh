#!/usr/bin/env bash
# phenoarm-cli simulate-leaves, train and diagnose end to end: a small simulated labelled set is
# trained on, a held-out set of other plants (another seed) is diagnosed, the accuracy is
# checked, and bad input (malformed or newer model, empty folder, missing class folder,
# unreadable and leafless images) is refused with a message.
# Usage: test_cli_diagnosis.sh PHENOARM_CLI
set -euo pipefail
cli="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect CODE TEXT CMD...: CMD exits with CODE and says TEXT (stdout or stderr).
expect() {
  local want="$1" text="$2"; shift 2
  set +e
  "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"; local code=$?
  set -e
  [ "$code" -eq "$want" ] || fail "$* exited $code, expected $want: $(cat "$tmp/err.txt")"
  grep -q -- "$text" "$tmp/out.txt" "$tmp/err.txt" || fail "$* did not say '$text': $(cat "$tmp/err.txt")"
}

# Symptoms of severity 0.6 over the whole view of the flat renderer: bench-diagnosis's
# strong-symptom case, where its windows along the leaf are right on most leaves (its 87 % per
# leaf is over severities 0.05..1, mild ones mostly missed, and half with symptoms only near
# the base). Flat, not the 3d default: this checks the command line's plumbing against those
# figures; with one leaf per plant 3d would image only the rolled whorl leaf, where 6 + 6
# plants are too few to train on. test_cli_leaf_imaging.sh trains on 3d renders.
"$cli" simulate-leaves --out "$tmp/train" --count 6 --leaves 1 --days 3 --seed 11 --severity 0.6 \
  --render flat > /dev/null || fail "simulate-leaves (training set) failed"
"$cli" simulate-leaves --out "$tmp/held" --count 4 --leaves 1 --days 2 --seed 12 --severity 0.6 \
  --render flat > /dev/null || fail "simulate-leaves (held-out set) failed"
# The 3d renders: the same names and counts; bad --render values and 3d-only limits refused.
"$cli" simulate-leaves --out "$tmp/three" --count 1 --leaves 2 --days 1 --seed 13 > "$tmp/three.txt" ||
  fail "simulate-leaves --render 3d failed"
grep -q "(3d," "$tmp/three.txt" || fail "3d is not the default render: $(cat "$tmp/three.txt")"
[ -f "$tmp/three/healthy/S13P000_leaf2_day1.png" ] && [ -f "$tmp/three/infected/S13P001_leaf1_day1.png" ] ||
  fail "3d renders not named PLANTID_leafL_dayD.png"
[ "$(wc -l < "$tmp/three/leaves.csv")" -eq 5 ] || fail "leaves.csv should list 4 images"
expect 2 "--render" "$cli" simulate-leaves --out "$tmp/bad" --render fancy
expect 2 "--render flat" "$cli" simulate-leaves --out "$tmp/bad" --leaves 4
expect 2 "--render flat" "$cli" simulate-leaves --out "$tmp/bad" --extent 0.5
[ "$(ls "$tmp/train/healthy" | wc -l)" -eq 18 ] || fail "6 healthy plants x 1 leaf x 3 days should be 18 images"
[ "$(ls "$tmp/held/infected" | wc -l)" -eq 8 ] || fail "4 infected plants x 1 leaf x 2 days should be 8 images"
expect 2 "already holds leaf images" "$cli" simulate-leaves --out "$tmp/held" --count 1

# An unreadable file and an image without a leaf are skipped, with their reasons.
echo "not an image" > "$tmp/train/healthy/junk.png"
/usr/bin/python3 - "$tmp/grey.png" <<'PY'
import struct, sys, zlib
w, h = 160, 120  # uniform dark grey: no green leaf to segment
raw = b"".join(b"\0" + bytes([60, 60, 60]) * w for _ in range(h))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                              + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
PY
cp "$tmp/grey.png" "$tmp/train/infected/empty_view.png"

"$cli" train --images "$tmp/train" --out "$tmp/model.json" --folds 3 > "$tmp/train.txt" ||
  fail "train failed: $(cat "$tmp/train.txt")"
grep -q "healthy: 19 images, 18 used" "$tmp/train.txt" || fail "healthy count wrong: $(grep healthy: "$tmp/train.txt")"
grep -q "infected: 19 images, 18 used" "$tmp/train.txt" || fail "infected count wrong: $(grep infected: "$tmp/train.txt")"
grep -q "Skipped images: 2" "$tmp/train.txt" || fail "two skipped images expected"
grep -q "junk.png: unreadable" "$tmp/train.txt" || fail "unreadable image not reported"
grep -q "empty_view.png: .*[Nn]o leaf" "$tmp/train.txt" || fail "leafless image not reported"
grep -q '"schema_version": 1' "$tmp/model.json" || fail "model file has no schema_version 1"
cv=$(sed -n 's/.*per image accuracy \([0-9.]*\) %.*/\1/p' "$tmp/train.txt")
[ -n "$cv" ] || fail "no cross-validated accuracy printed"
echo "cross-validated accuracy per image (3 folds by plant): $cv %"
# The held-out calls calibrate the probabilities: the fitted temperature is printed and stored.
temperature=$(sed -n 's/^Calibration: temperature \([0-9.e+]*\) fitted on the 12 held-out plant calls.*/\1/p' "$tmp/train.txt")
[ -n "$temperature" ] || fail "no calibration over the 12 training plants printed: $(grep -i calib "$tmp/train.txt")"
python3 -c "import json, sys; t = json.load(open(sys.argv[1]))['temperature']; sys.exit(not (abs(t - float(sys.argv[2])) <= 0.01 * t and t >= 1))" \
  "$tmp/model.json" "$temperature" || fail "model.json's temperature is not the printed $temperature"

# Held-out plants. Bound 75 % per image: well above chance (50 %, what swapped labels, shuffled
# features or unnormalised posteriors give) and below bench-diagnosis's figure for strong
# symptoms, so the test fails on a broken pipeline, not on the sim's spread over 16 images.
"$cli" diagnose --model "$tmp/model.json" "$tmp/held" > "$tmp/diag.txt" ||
  fail "diagnose failed: $(cat "$tmp/diag.txt")"
acc=$(sed -n 's/^Accuracy per image: \([0-9.]*\) %.*/\1/p' "$tmp/diag.txt")
plant_acc=$(sed -n 's/^Accuracy per plant: \([0-9.]*\) %.*/\1/p' "$tmp/diag.txt")
echo "held-out accuracy per image: $acc %, per plant: $plant_acc %"
awk -v a="$acc" 'BEGIN { exit !(a >= 75) }' || fail "held-out accuracy per image $acc % < 75 %"
awk -v a="$plant_acc" 'BEGIN { exit !(a >= 75) }' || fail "held-out accuracy per plant $plant_acc % < 75 %"
[ "$(grep -c "^plant S12P" "$tmp/diag.txt")" -eq 8 ] || fail "expected 8 plant calls (S12P000..S12P007)"
grep -q "^plant S12P007 .*images=2 truth=infected" "$tmp/diag.txt" || fail "plant S12P007 should combine its 2 images"
# Every printed posterior sums to 1 (normalised).
awk '{ s = 0; n = 0; for (i = 1; i <= NF; ++i) if (split($i, kv, "=") == 2 && $i ~ /^p\(/) { s += kv[2]; ++n }
       if (n > 0 && (n != 2 || s < 0.9998 || s > 1.0002)) { print; bad = 1 } } END { exit bad }' \
  "$tmp/diag.txt" || fail "posteriors do not sum to 1"

# One image given as a file: one line, no plant accuracy (no label), exit 0.
one=$(ls "$tmp/held/infected" | head -n 1)
expect 0 "call=" "$cli" diagnose --model "$tmp/model.json" "$tmp/held/infected/$one"
# A leafless image: listed with the reason, exit 1.
expect 1 "not diagnosed" "$cli" diagnose --model "$tmp/model.json" "$tmp/grey.png"

# Bad input: exit 2 with a message that says what is wrong.
mkdir -p "$tmp/empty" "$tmp/onlyhealthy/healthy"
cp "$tmp/train/healthy/"S11P000_* "$tmp/onlyhealthy/healthy/"
head -c 200 "$tmp/model.json" > "$tmp/truncated.json"
sed 's/"schema_version": 1/"schema_version": 99/' "$tmp/model.json" > "$tmp/newer.json"
expect 2 "truncated.json" "$cli" diagnose --model "$tmp/truncated.json" "$tmp/held"
expect 2 "newer" "$cli" diagnose --model "$tmp/newer.json" "$tmp/held"
expect 2 "no such\|does not exist\|not found\|missing" "$cli" diagnose --model "$tmp/missing.json" "$tmp/held"
expect 2 "holds no leaf images" "$cli" diagnose --model "$tmp/model.json" "$tmp/empty"
expect 2 "does not exist" "$cli" diagnose --model "$tmp/model.json" "$tmp/nowhere"
expect 2 "has no healthy/" "$cli" train --images "$tmp/empty" --out "$tmp/m2.json"
expect 2 "has no infected/" "$cli" train --images "$tmp/onlyhealthy" --out "$tmp/m2.json"
expect 2 "is not a folder" "$cli" train --images "$tmp/nowhere" --out "$tmp/m2.json"
expect 2 "--grey-levels" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --grey-levels 1
expect 2 "--windows" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --windows diagonal
expect 2 "--leaf-features" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --leaf-features all
expect 2 "--split-leaves" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --split-leaves maybe
expect 2 "--angles" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --angles some
expect 2 "needs a colour channel" "$cli" train --images "$tmp/train" --out "$tmp/m2.json" --channel none --leaf-features anomaly
[ ! -e "$tmp/m2.json" ] || fail "a refused training wrote a model"
# The whole-leaf colour features are in the default model's columns and out with none.
grep -q '"leaf_hue:frac_pale_10"' "$tmp/model.json" || fail "the default model lacks the whole-leaf features"
"$cli" train --images "$tmp/train" --out "$tmp/m3.json" --folds 3 --leaf-features none > /dev/null ||
  fail "train --leaf-features none failed"
! grep -q '"leaf_hue:' "$tmp/m3.json" || fail "--leaf-features none still wrote whole-leaf columns"
echo "diagnosis CLI: OK"
