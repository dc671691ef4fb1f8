# Sourced by the CLI tests that need melfa-sim: a temporary folder ($tmp), cleanup on exit,
# fail(), and start_sim [OPTIONS] (melfa-sim on a free loopback port at 20x speed; sets $port).
# Needs $melfa_sim set by the caller.
tmp=$(mktemp -d)
sim_pid=""
cleanup() {
  if [ -n "$sim_pid" ]; then kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

start_sim() {
  if [ -n "$sim_pid" ]; then kill "$sim_pid"; wait "$sim_pid" 2>/dev/null || true; fi
  rm -f "$tmp/sim.log"  # else the previous simulator's port could be read
  "$melfa_sim" --port 0 --time-scale 20 "$@" > "$tmp/sim.log" 2>&1 &
  sim_pid=$!
  for _ in $(seq 50); do
    # The log may not exist yet: the background process opens it.
    port=$(sed -n 's/.*listening on [0-9.]*:\([0-9]*\).*/\1/p' "$tmp/sim.log" 2>/dev/null || true)
    [ -n "$port" ] && return 0
    sleep 0.1
  done
  fail "melfa-sim did not start: $(cat "$tmp/sim.log")"
}
