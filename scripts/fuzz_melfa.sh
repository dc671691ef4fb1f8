#!/usr/bin/env bash
# Runs the libFuzzer target for the MELFA reply decoder for a bounded time.
# Usage: scripts/fuzz_melfa.sh [seconds=60] [build-dir=build/fuzz]
# Needs clang++ and libFuzzer (Debian: clang, libclang-rt-14-dev); skips with exit 0 without them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
out="${2:-$root/build/fuzz}"
cxx="$(command -v clang++ || true)"
if [[ -z "$cxx" ]]; then
  echo "fuzz_melfa: clang++ not found; install clang and libclang-rt-14-dev to fuzz. Skipped."
  exit 0
fi
mkdir -p "$out/corpus"
"$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -DPHENOARM_LIBFUZZER -I"$root" -isystem /usr/include/eigen3 \
  "$root/bench/bench_melfa_decoder_fuzz.cpp" "$root/devices/arm/melfa_codec.cpp" "$root/core/pose.cpp" \
  -o "$out/fuzz_melfa_decoder"
# Seed corpus: the manual's reply forms.
printf 'QoK\r' >"$out/corpus/ok"
printf 'Qok4140;2' >"$out/corpus/error"
printf 'QeR5640' >"$out/corpus/busy"
printf 'QoKX;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93;L1;0.00;;6,0;100;0.00;00000000' >"$out/corpus/pposf"
printf 'Qok2.MB5;100;100;5;A1124220;1;1;;;;;;;;;REP;START;1;0' >"$out/corpus/state"
printf '(400.00,-12.35,600.00,180.00,0.00,-90.50)(6,0)' >"$out/corpus/literal"
"$out/fuzz_melfa_decoder" -max_total_time="$seconds" -max_len=512 -artifact_prefix="$out/" -print_final_stats=1 "$out/corpus"
