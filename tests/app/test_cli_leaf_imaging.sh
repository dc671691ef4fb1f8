#!/usr/bin/env bash
# phenoarm-cli image-leaves and diagnose on sessions, end to end against melfa-sim on loopback:
# simulated plants are scanned (simulate), processed, their top leaves imaged by the arm with
# the simulated DSLR, and diagnosed with a model trained on simulated leaves; the calls are
# compared with the plants' truth, the manifests' images entries and the traits.json diagnosis
# block are checked, and bad input is refused with a message.
# Usage: test_cli_leaf_imaging.sh PHENOARM_CLI MELFA_SIM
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
  [ "$code" -eq "$want" ] || fail "$* exited $code, expected $want: $(cat "$tmp/err.txt")"
  grep -q -- "$text" "$tmp/out.txt" "$tmp/err.txt" || fail "$* did not say '$text': $(cat "$tmp/out.txt" "$tmp/err.txt")"
}

# The model: simulated leaves with severities drawn per plant (simulate-leaves' default,
# 0.05..1, wider than the simulated plants' 0.3..1).
"$cli" simulate-leaves --out "$tmp/train" --count 8 --leaves 1 --days 3 --seed 11 > /dev/null ||
  fail "simulate-leaves failed"
"$cli" train --images "$tmp/train" --out "$tmp/model.json" --folds 2 > /dev/null || fail "train failed"

# Plants 1..PLANTS (simulate gives plant i seed 1 + i), each scanned, processed, imaged. On
# the default station layout plant 1's collared leaves are out of the arm's reach and its
# whorl, imaged from the arm's side, is too narrow for a texture window: it is called from
# the leaf's colour alone.
plants=${PLANTS:-4}
"$cli" simulate --out "$tmp/s" --count "$plants" --seed 1 --created 2026-12-14T10:00:00Z \
  > "$tmp/sessions.txt" 2> /dev/null || fail "simulate failed"
mapfile -t sessions < "$tmp/sessions.txt"
[ "${#sessions[@]}" -eq "$plants" ] || fail "expected $plants sessions"
# Before processing: refused, nothing moves.
start_sim
expect 2 "phenoarm-cli process" "$cli" image-leaves "${sessions[0]}" --arm "127.0.0.1:$port"
"$cli" process "${sessions[@]}" > /dev/null 2>&1 || fail "process failed"

for s in "${sessions[@]}"; do
  "$cli" image-leaves "$s" --arm "127.0.0.1:$port" --settle-ms 0 > "$tmp/img.txt" 2> "$tmp/img_err.txt" ||
    fail "image-leaves $s failed: $(cat "$tmp/img.txt" "$tmp/img_err.txt")"
  cat "$tmp/img.txt"
done

# Every manifest still reads and lists its leaf images as the session format says; the files exist.
/usr/bin/python3 - "${sessions[@]}" <<'PY' || fail "manifest images entries are not as specified"
import json, os, re, sys
for s in sys.argv[1:]:
    m = json.load(open(os.path.join(s, "session.json")))
    images = m["images"]
    assert 1 <= len(images) <= 2, (s, len(images))
    for i, e in enumerate(images):
        assert e["purpose"] == "diagnosis", e
        assert isinstance(e["leaf_index"], int), e
        assert len(e["T_base_flange"]) == 16 and e["T_base_flange"][12:] == [0, 0, 0, 1], e
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z", e["time"]), e
        assert e["file"] == "images/leaf_%02d.png" % i, e
        assert os.path.getsize(os.path.join(s, e["file"])) > 0, e
    assert len(m["views"]) == 5, s  # the default plan
PY

# Diagnose the sessions; keep traits.json before, to check that only the block changes.
for s in "${sessions[@]}"; do cp "$s/results/traits.json" "$s/traits.before.json"; done
"$cli" diagnose --model "$tmp/model.json" "${sessions[@]}" > "$tmp/diag.txt" 2> "$tmp/diag_err.txt" ||
  fail "diagnose failed: $(cat "$tmp/diag.txt" "$tmp/diag_err.txt")"
cat "$tmp/diag.txt"
/usr/bin/python3 - "${sessions[@]}" <<'PY' > "$tmp/calls.txt" || fail "diagnosis block wrong or traits.json changed"
import json, os, sys
for s in sys.argv[1:]:
    before = json.load(open(os.path.join(s, "traits.before.json")))
    after = json.load(open(os.path.join(s, "results", "traits.json")))
    d = after["diagnosis"]
    assert d["call"] in ("positive", "negative", "uncertain"), d
    assert 0 <= d["infected_probability"] <= 1, d
    m = json.load(open(os.path.join(s, "session.json")))
    assert [e["leaf_index"] for e in d["per_leaf"]] == [e["leaf_index"] for e in m["images"]], d
    assert list(before) == list(after), "keys changed"
    before.pop("diagnosis"); after.pop("diagnosis")
    assert before == after, "traits.json changed outside the diagnosis block"
    truth = json.load(open(os.path.join(s, "truth", "truth.json")))["plant"]
    print(os.path.basename(s), "infected" if truth["infected"] else "healthy",
          truth.get("infection_severity", 0), d["call"], d["infected_probability"])
PY
cat "$tmp/calls.txt"
# Plant 1's call is from its leaf's colour alone, and says so.
grep -q "SIM-1/images/leaf_00.png .*(whole-leaf colour only" "$tmp/diag.txt" ||
  fail "plant 1's leaf is not called from its colour alone"
/usr/bin/python3 - "${sessions[0]}" <<'PY' || fail "plant 1's colour-only call is not recorded"
import json, os, sys
d = json.load(open(os.path.join(sys.argv[1], "results", "traits.json")))["diagnosis"]
assert [e.get("leaf_colour_only", False) for e in d["per_leaf"]] == [True], d
PY
# Both kinds of plant are among them (half the seeds are infected; checked for seeds 1..4),
# and every plant's probability is on its truth's side of 0.5: the infected plants' severities
# (0.3..1, x0.8..1.2 per leaf) are in the range where the test_cli_diagnosis model is right on
# most leaves, and two leaves per plant are combined. The model's probabilities are calibrated
# on only 16 training plants, so a plant near 0.5 may be called "uncertain" (that is the call
# for a lab to confirm by ELISA, not a wrong one); none may be called the wrong way.
grep -q " infected " "$tmp/calls.txt" || fail "no infected plant among the simulated ones"
grep -q " healthy " "$tmp/calls.txt" || fail "no healthy plant among the simulated ones"
correct=$(awk '($2 == "infected" && $5 > 0.5) || ($2 == "healthy" && $5 < 0.5)' "$tmp/calls.txt" | wc -l)
wrong=$(awk '($2 == "infected" && $4 == "negative") || ($2 == "healthy" && $4 == "positive")' "$tmp/calls.txt" | wc -l)
echo "per-plant diagnosis of imaged simulated plants: $correct of $plants on the right side of 0.5, $wrong called wrong"
[ "$correct" -eq "$plants" ] || fail "only $correct of $plants plants on the right side of 0.5"
[ "$wrong" -eq 0 ] || fail "$wrong plants called the wrong way"

# A second image-leaves run images nothing new.
expect 0 "imaged before" "$cli" image-leaves "${sessions[0]}" --arm "127.0.0.1:$port" --settle-ms 0

# Bad input: exit 2 with a message, nothing moves.
expect 2 "--arm" "$cli" image-leaves "${sessions[0]}"
expect 2 "--dslr" "$cli" image-leaves "${sessions[0]}" --arm "127.0.0.1:$port" --dslr flash
expect 2 "--replay" "$cli" image-leaves "${sessions[0]}" --arm "127.0.0.1:$port" --dslr replay
expect 2 "not found" "$cli" image-leaves "$tmp/nowhere" --arm "127.0.0.1:$port"
expect 2 "--leaves" "$cli" image-leaves "${sessions[0]}" --arm "127.0.0.1:$port" --leaves 0
# A session without leaf images: diagnose says so and exits 1, traits.json untouched.
"$cli" simulate --out "$tmp/n" --count 1 --seed 9 --created 2026-12-14T10:00:00Z > "$tmp/n.txt" 2> /dev/null
bare=$(cat "$tmp/n.txt")
"$cli" process "$bare" > /dev/null 2>&1
cp "$bare/results/traits.json" "$tmp/bare_before.json"
expect 1 "image-leaves" "$cli" diagnose --model "$tmp/model.json" "$bare"
cmp -s "$bare/results/traits.json" "$tmp/bare_before.json" || fail "a failed diagnosis changed traits.json"
echo "cli leaf imaging: OK"
