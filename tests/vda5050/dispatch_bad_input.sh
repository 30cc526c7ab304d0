#!/usr/bin/env bash
# relayplan-dispatch refuses a plan whose robot id (the default serial number)
# cannot be an MQTT topic level, with exit code 2 before it connects anywhere
# (ctest: vda5050_dispatch_bad_input). Without the check it would publish the
# orders on other topics (or fail on each publish) and wait for states that
# never come until --timeout-s (exit 3).
# Usage: dispatch_bad_input.sh --relayctl BIN --dispatch BIN
set -u
relayctl="" dispatch=""
while [ $# -gt 0 ]; do
  case "$1" in
    --relayctl) relayctl="$2"; shift 2 ;;
    --dispatch) dispatch="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
fail() { echo "FAIL  $*"; exit 1; }
work="$(mktemp -d "${TMPDIR:-/tmp}/relayplan-dispatch-bad.XXXXXX")"
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill "$pid"; wait "$pid" 2>/dev/null; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$relayctl" plan --local --quiet --map "$repo/examples/maps/room-64-64-16.map" --resolution 1 --bs 10,10 \
  --random-goals 2 --seed 1 --robots 2 --range-m 12 --json >"$work/plan.json" 2>"$work/relayctl.err" ||
  { cat "$work/relayctl.err"; fail "relayctl plan"; }
# Robot r0 becomes "r/0" everywhere (a topic separator in its serial number).
/usr/bin/python3 - "$work/plan.json" "$work/bad.json" <<'PY' || fail "rewriting the plan"
import json, re, sys
text = open(sys.argv[1]).read()
bad, n = re.subn(r'"r0"', '"r/0"', text)
json.loads(bad)
assert n > 0, "no robot r0 in the plan"
open(sys.argv[2], "w").write(bad)
PY
grep -q '"r/0"' "$work/bad.json" || fail "no robot renamed"

# A loopback port nobody listens on (bound and closed again): the dispatcher
# must not get as far as connecting.
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
# run_dispatch OUT ERR ARGS...: runs the dispatcher, waits at most 15 s for it
# to end by itself and sets rc to its exit code ("" when it did not end).
run_dispatch() {
  local out=$1 err=$2
  shift 2
  "$dispatch" "$@" >"$out" 2>"$err" &
  pid=$!
  rc=""
  for _ in $(seq 150); do
    if ! kill -0 "$pid" 2>/dev/null; then wait "$pid"; rc=$?; pid=""; return; fi
    sleep 0.1
  done
}

run_dispatch "$work/out" "$work/err" --plan "$work/bad.json" --broker-port "$port" --timeout-s 5
[ "$rc" = 2 ] || { cat "$work/err"; fail "exit code '$rc', expected 2"; }
expected='relayplan-dispatch: --serial: the serial "r/0" must be non-empty, without '"'"'/'"'"', '"'"'+'"'"' or '"'"'#'"'"' (name one with --serial ROBOT=SERIAL)'
[ "$(cat "$work/err")" = "$expected" ] || { cat "$work/err"; fail "message differs from: $expected"; }

# The same plan runs past the check when that robot gets a valid serial.
run_dispatch "$work/out2" "$work/err2" --plan "$work/bad.json" --serial r/0=AGV-0 --broker-port "$port" --timeout-s 1
[ "$rc" = 3 ] || { cat "$work/err2"; fail "with --serial: exit code '$rc', expected 3 (timeout, no broker)"; }
echo "PASS  a robot id that is no topic level is refused (exit 2); with --serial the plan is accepted"
exit 0
