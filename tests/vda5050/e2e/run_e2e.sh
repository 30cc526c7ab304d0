#!/usr/bin/env bash
# End-to-end run of a plan on virtual VDA 5050 vehicles (ctest: vda5050_e2e,
# issue 14), all real parts on 127.0.0.1:
#   1. relayctl plan --local on examples/maps/room-64-64-16.map (MovingAI, 1 m
#      cells): 20 robots, 20 goals, range 12 m, service 5 s, --vda5050-out;
#      every order file is checked with vda-5050-lib's VDA 5050 2.0 validator;
#   2. a mosquitto broker (Debian) on a free loopback port, started here;
#   3. relayplan-dispatch on the plan (--time-scale = the vehicles' time lapse);
#   4. the virtual fleet (fleet.js: vda-5050-lib AgvController +
#      VirtualAgvAdapter, pinned by package-lock.json and installed by `npm ci`
#      into the test's own folder in the build tree); every third vehicle is
#      slow; a monitor validates every order and update on the broker;
#   5. the dispatcher must finish (exit 0); the realised timeline it built
#      from the vehicles' reports goes through the plan validator
#      (vda5050_check_realised: dependencies, durations, every service's chain
#      standing); every goal served; no invalid message, no vehicle error;
#   6. a vehicle that still reports no order 3 s after it was sent gets it
#      again (lost_order.js stands in for the fleet); SIGTERM then stops the
#      dispatcher with exit code 4.
# Every process is started here and stopped by its PID. Exit 0 pass, 1 fail,
# 77 skipped (mosquitto, node or npm missing; RELAYPLAN_VDA5050_STRICT=1
# makes that a failure).
# Usage: run_e2e.sh --relayctl BIN --dispatch BIN --checker BIN --npm-dir DIR
#        [--time-lapse K] [--robots N] [--goals G] [--slow-every S] [--keep DIR]
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
relayctl="" dispatch="" checker="" npm_dir="" keep=""
time_lapse=20 robots=20 goals=20 slow_every=3
while [ $# -gt 0 ]; do
  case "$1" in
    --relayctl) relayctl="$2"; shift 2 ;;
    --dispatch) dispatch="$2"; shift 2 ;;
    --checker) checker="$2"; shift 2 ;;
    --npm-dir) npm_dir="$2"; shift 2 ;;
    --time-lapse) time_lapse="$2"; shift 2 ;;
    --robots) robots="$2"; shift 2 ;;
    --goals) goals="$2"; shift 2 ;;
    --slow-every) slow_every="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) echo "run_e2e.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

skip() {
  echo "SKIP: $*"
  if [ "${RELAYPLAN_VDA5050_STRICT:-0}" = 1 ]; then exit 1; fi
  exit 77
}
fail() { echo "FAIL: $*"; exit 1; }

mosquitto_bin="$(command -v mosquitto || true)"
[ -z "$mosquitto_bin" ] && [ -x /usr/sbin/mosquitto ] && mosquitto_bin=/usr/sbin/mosquitto
[ -n "$mosquitto_bin" ] || skip "mosquitto not found (docker/install-deps.sh test installs it)"
command -v node >/dev/null || skip "node not found"
command -v npm >/dev/null || skip "npm not found"
for bin in "$relayctl" "$dispatch" "$checker"; do [ -x "$bin" ] || fail "not executable: $bin"; done

work="$(mktemp -d "${TMPDIR:-/tmp}/relayplan-vda5050-e2e.XXXXXX")"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do
    if kill -0 "$pid" 2>/dev/null; then kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; fi
  done
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp -r "$work"/. "$keep"/; fi
  rm -rf "$work"
}
trap cleanup EXIT

# --- npm: the pinned packages in the test's own folder ------------------------
mkdir -p "$npm_dir"
if ! cmp -s "$here/package-lock.json" "$npm_dir/package-lock.json" || [ ! -d "$npm_dir/node_modules/vda-5050-lib" ]; then
  cp "$here/package.json" "$here/package-lock.json" "$npm_dir/"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error) >"$work/npm.log" 2>&1 ||
    { cat "$work/npm.log"; fail "npm ci in $npm_dir"; }
fi
export NODE_PATH="$npm_dir/node_modules"

# --- 1. the plan and its first orders ----------------------------------------
map="$repo/examples/maps/room-64-64-16.map"
speed=0.2 service=5
"$relayctl" plan --local --quiet --map "$map" --resolution 1 --bs 10,10 --random-goals "$goals" --seed 1 \
  --robots "$robots" --range-m 12 --speed-mps "$speed" --service-time-s "$service" --json \
  --vda5050-out "$work/orders" >"$work/plan.json" 2>"$work/relayctl.err" ||
  { cat "$work/relayctl.err"; fail "relayctl plan"; }
node "$here/fleet.js" --validate-files "$work/orders" >"$work/files.json" 2>"$work/files.err" ||
  { cat "$work/files.err"; fail "an order file of relayctl plan --vda5050-out fails the VDA 5050 2.0 validator"; }
echo "PASS  orders from relayctl plan --vda5050-out validate: $(cat "$work/files.json")"
holds="$(/usr/bin/python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["plan"]; print(sum(t["kind"]=="TASK_KIND_HOLD" for t in p["tasks"]))' "$work/plan.json")"
[ "$holds" -gt 0 ] || fail "the plan has no relay chain (no HOLD task): the test would not exercise chains"

# --- 2. the broker --------------------------------------------------------------
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\n' "$port" >"$work/mosquitto.conf"
"$mosquitto_bin" -c "$work/mosquitto.conf" >"$work/mosquitto.log" 2>&1 &
pids+=($!)
broker_pid=$!
for _ in $(seq 100); do
  /usr/bin/python3 -c 'import socket,sys; socket.create_connection(("127.0.0.1", int(sys.argv[1])), 0.2)' "$port" \
    2>/dev/null && break
  sleep 0.1
done
kill -0 "$broker_pid" 2>/dev/null || { cat "$work/mosquitto.log"; fail "mosquitto did not start"; }

# --- 3. the dispatcher ----------------------------------------------------------
"$dispatch" --plan "$work/plan.json" --broker-port "$port" --interface-name uagv --manufacturer relayplan \
  --service-action noop --time-scale "$time_lapse" --timeout-s 240 --realised-out "$work/realised.json" \
  >"$work/summary.json" 2>"$work/dispatch.log" &
dispatch_pid=$!
pids+=("$dispatch_pid")
for _ in $(seq 100); do grep -q "connected to" "$work/dispatch.log" && break; sleep 0.1; done
grep -q "connected to" "$work/dispatch.log" || { cat "$work/dispatch.log"; fail "the dispatcher did not connect"; }

# --- 4. the fleet ---------------------------------------------------------------
node "$here/fleet.js" --broker-port "$port" --interface uagv --manufacturer relayplan --orders "$work/orders" \
  --plan "$work/plan.json" \
  --speed "$speed" --time-lapse "$time_lapse" --slow-every "$slow_every" --seed 1 --report "$work/report.json" \
  >"$work/fleet.log" 2>&1 &
fleet_pid=$!
pids+=("$fleet_pid")

# --- 5. run to the end, then check ------------------------------------------------
wait "$dispatch_pid"
dispatch_rc=$?
kill -TERM "$fleet_pid" 2>/dev/null
for _ in $(seq 150); do [ -s "$work/report.json" ] && break; sleep 0.1; done
wait "$fleet_pid" 2>/dev/null
grep -c "release t=" "$work/dispatch.log" | sed 's/^/releases logged: /'
[ "$dispatch_rc" -eq 0 ] || { tail -20 "$work/dispatch.log"; cat "$work/fleet.log"; fail "relayplan-dispatch exited $dispatch_rc"; }
[ -s "$work/report.json" ] || { cat "$work/fleet.log"; fail "the fleet wrote no report"; }
echo "summary: $(cat "$work/summary.json")"
/usr/bin/python3 - "$work/summary.json" "$work/report.json" <<'EOF' || fail "message checks"
import json, sys
summary = json.load(open(sys.argv[1]))
report = json.load(open(sys.argv[2]))
problems = []
if summary["result"] != "done" or summary["tasks_ended"] != summary["tasks"]:
    problems.append(f"the plan did not end: {summary}")
if report["invalid_orders"]:
    problems.append(f"{len(report['invalid_orders'])} orders fail the VDA 5050 2.0 validator: {report['invalid_orders'][:3]}")
if report["orders_seen"] != summary["orders_sent"]:
    problems.append(f"the monitor saw {report['orders_seen']} orders, the dispatcher sent {summary['orders_sent']}")
if not summary["order_updates"] <= report["order_updates_seen"] <= summary["order_updates"] + summary["resends"]:
    problems.append(f"the monitor saw {report['order_updates_seen']} updates, the dispatcher sent "
                    f"{summary['order_updates']} (+ {summary['resends']} resent)")
if report["vehicle_errors"]:
    problems.append(f"vehicles reported errors: {report['vehicle_errors'][:5]}")
if report["chain_violations"]:
    problems.append(f"{len(report['chain_violations'])} chain violations seen in reported positions: {report['chain_violations'][:5]}")
if not (report["services_checked"] == report["services_seen_finished"] == report["services_total"] > 0):
    problems.append(f"of {report['services_total']} services, seen running {report['services_checked']}, "
                    f"finished {report['services_seen_finished']}")
if report["invalid_states"]:
    problems.append(f"{report['invalid_states']} state messages fail the validator")
for p in problems:
    print("  " + p)
print(f"PASS  {report['orders_seen']} orders ({report['order_updates_seen']} updates) validated on the broker, "
      f"{report['states_seen']} states, {report['services_checked']} services with their chains standing in the "
      f"reported positions, slow vehicles {report['slow_vehicles']}" if not problems else "")
sys.exit(1 if problems else 0)
EOF
"$checker" "$map" --resolution 1 "$work/plan.json" "$work/realised.json" --speed-mps "$speed" \
  --service-time-s "$service" >"$work/check.json" || { cat "$work/check.json"; fail "the realised timeline"; }
echo "PASS  realised timeline: $(cat "$work/check.json")"

# --- 6. a lost order is sent again; SIGTERM ----------------------------------------
"$dispatch" --plan "$work/plan.json" --broker-port "$port" --timeout-s 60 >"$work/term.json" 2>"$work/term.log" &
term_pid=$!
pids+=("$term_pid")
for _ in $(seq 100); do grep -q "connected to" "$work/term.log" && break; sleep 0.1; done
node "$here/lost_order.js" --broker-port "$port" --interface uagv --manufacturer relayplan --orders "$work/orders" \
  >"$work/lost.json" 2>&1 || { cat "$work/lost.json" "$work/term.log"; fail "a lost order was not sent again"; }
echo "PASS  a vehicle still without its order gets it again: $(cat "$work/lost.json")"
kill -TERM "$term_pid"
term_rc=""
for _ in $(seq 100); do
  if ! kill -0 "$term_pid" 2>/dev/null; then wait "$term_pid"; term_rc=$?; break; fi
  sleep 0.1
done
[ "$term_rc" = 4 ] || { cat "$work/term.log"; fail "SIGTERM: the dispatcher exit code is '$term_rc', expected 4"; }
echo "PASS  SIGTERM stops a running dispatcher with exit code 4"

kill -TERM "$broker_pid"; wait "$broker_pid" 2>/dev/null
echo "PASS  vda5050 end-to-end"
exit 0
