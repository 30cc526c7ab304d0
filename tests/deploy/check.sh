#!/usr/bin/env bash
# Offline check of deploy/ (ctest: deploy_manifests, label "deploy"):
#   a. `kubectl kustomize deploy/` renders
#   b. every rendered object validates against its Kubernetes schema
#      (npm kubernetes-models@4.5.1 + yaml, pinned by tests/deploy/package-lock.json,
#      installed into $RELAYPLAN_NPM_CACHE, default $HOME/.cache/relayplan-npm)
#      plus the project's deployment rules (tests/deploy/validate-k8s.js)
#   c. `nginx -t` on deploy/nginx/nginx.conf and deploy/nginx/local/nginx.conf,
#      `haproxy -c` on deploy/haproxy/*.cfg
#   d. map affinity and failover through the local nginx config in front of
#      three real relayplan-server processes (tests/deploy/affinity_test.py)
#   e. the same through the local haproxy config
# A part whose tool is missing (kubectl, npm/node, nginx, haproxy, python3-grpcio,
# the server binary) is skipped with a message saying so; a part that runs and
# fails fails the check. Exit 0 when nothing failed, 1 when a part failed (or,
# with RELAYPLAN_DEPLOY_STRICT=1, was skipped), 77 when every part was skipped.
# Usage: tests/deploy/check.sh [--server PATH/relayplan-server]
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
server=""
while [ $# -gt 0 ]; do
  case "$1" in
    --server) server="$2"; shift 2 ;;
    *) echo "check.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
if [ -z "$server" ]; then
  for candidate in "$repo"/build/server/relayplan-server "$repo"/build-*/server/relayplan-server; do
    if [ -x "$candidate" ]; then server="$candidate"; break; fi
  done
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/relayplan-deploy-check.XXXXXX")"
trap 'rm -rf "$work"' EXIT
failed=()
skipped=()
passed=0
pass() { echo "PASS  $*"; passed=$((passed + 1)); }
fail() { echo "FAIL  $*"; failed+=("$1"); }
skip() { echo "SKIP  $*"; skipped+=("$1"); }

# --- a. render ------------------------------------------------------------------
rendered="$work/rendered.yaml"
if command -v kubectl >/dev/null; then
  if kubectl kustomize "$repo/deploy" >"$rendered" 2>"$work/kustomize.err"; then
    pass "a kustomize: $(grep -c '^kind:' "$rendered") objects rendered"
  else
    fail a "kubectl kustomize deploy/:"; sed 's/^/      /' "$work/kustomize.err"
    rendered=""
  fi
else
  skip a "kubectl not found (kubectl kustomize deploy/ not checked)"
  rendered=""
fi

# --- b. schema --------------------------------------------------------------------
if [ -z "$rendered" ]; then
  skip b "schema check needs the rendered manifests (part a)"
elif ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  skip b "node/npm not found (schema check with kubernetes-models@4.5.1 not run)"
else
  cache="${RELAYPLAN_NPM_CACHE:-$HOME/.cache/relayplan-npm}"
  mkdir -p "$cache"
  # Reinstall only when the pinned lock file changed.
  if ! cmp -s "$here/package-lock.json" "$cache/package-lock.json" || [ ! -d "$cache/node_modules/kubernetes-models" ]; then
    cp "$here/package.json" "$here/package-lock.json" "$cache/"
    if ! (cd "$cache" && timeout 120 npm ci --no-audit --no-fund --loglevel=error) >"$work/npm.log" 2>&1; then
      rm -f "$cache/package-lock.json"
      skip b "npm ci in $cache failed (registry unreachable?):"; tail -n 5 "$work/npm.log" | sed 's/^/      /'
      cache=""
    fi
  fi
  if [ -n "$cache" ]; then
    if out="$(NODE_PATH="$cache/node_modules" node "$here/validate-k8s.js" "$rendered" 2>&1)"; then
      pass "b schema: $out"
    else
      fail b "schema / rules:"; echo "$out" | sed 's/^/      /'
    fi
  fi
fi

# --- c. balancer configs --------------------------------------------------------------
if command -v nginx >/dev/null; then
  ok=1
  # The in-cluster config names the headless Service, which does not resolve
  # here: test a copy pointing at 127.0.0.1 with its /tmp paths in the scratch folder.
  mkdir -p "$work/nginx-k8s" "$work/nginx-local"
  sed -e 's/relayplan-headless:50051/127.0.0.1:50051/' -e "s#/tmp/#$work/nginx-k8s/#g" \
    "$repo/deploy/nginx/nginx.conf" >"$work/nginx-k8s/nginx.conf"
  if ! nginx -t -q -p "$work/nginx-k8s" -e stderr -c "$work/nginx-k8s/nginx.conf" 2>"$work/nginx-k8s.err"; then
    ok=0; fail c "nginx -t deploy/nginx/nginx.conf:"; sed 's/^/      /' "$work/nginx-k8s.err"
  fi
  if ! nginx -t -q -p "$work/nginx-local" -e stderr -c "$repo/deploy/nginx/local/nginx.conf" 2>"$work/nginx-local.err"; then
    ok=0; fail c "nginx -t deploy/nginx/local/nginx.conf:"; sed 's/^/      /' "$work/nginx-local.err"
  fi
  # The two nginx files must keep the same balancing directives.
  for directive in 'hash $http_x_map_digest consistent;' 'client_max_body_size 64m;' 'keepalive_requests 1000000;' \
                   'grpc_next_upstream error timeout;' 'grpc_read_timeout 300s;' 'http2;'; do
    for f in "$repo/deploy/nginx/nginx.conf" "$repo/deploy/nginx/local/nginx.conf"; do
      if ! grep -qF -- "$directive" "$f"; then ok=0; fail c "${f#"$repo"/} lacks '$directive'"; fi
    done
  done
  [ "$ok" -eq 1 ] && pass "c nginx -t: deploy/nginx/nginx.conf and deploy/nginx/local/nginx.conf"
else
  skip c "nginx not found (apt-get install nginx): nginx -t not run"
fi
if command -v haproxy >/dev/null; then
  if POD_NAMESPACE=default haproxy -c -q -f "$repo/deploy/haproxy/haproxy.cfg" >"$work/haproxy.err" 2>&1 \
     && haproxy -c -q -f "$repo/deploy/haproxy/local.cfg" >>"$work/haproxy.err" 2>&1; then
    pass "c haproxy -c: deploy/haproxy/haproxy.cfg and local.cfg"
  else
    fail c "haproxy -c:"; sed 's/^/      /' "$work/haproxy.err"
  fi
else
  skip c "haproxy not found: haproxy -c not run"
fi

# --- d. affinity through nginx ----------------------------------------------------------
if ! command -v nginx >/dev/null; then
  skip d "nginx not found: affinity test not run"
elif [ -z "$server" ] || [ ! -x "$server" ]; then
  skip d "relayplan-server binary not found (pass --server PATH): affinity test not run"
elif ! /usr/bin/python3 -c 'import grpc' 2>/dev/null; then
  skip d "/usr/bin/python3 has no grpc module (apt-get install python3-grpcio): affinity test not run"
else
  if /usr/bin/python3 "$here/affinity_test.py" --server "$server" \
       --nginx-conf "$repo/deploy/nginx/local/nginx.conf" --timeout 45 >"$work/affinity.out" 2>&1; then
    pass "d affinity:"; sed 's/^/      /' "$work/affinity.out"
  else
    fail d "affinity:"; sed 's/^/      /' "$work/affinity.out"
  fi
fi

# --- e. affinity through haproxy ---------------------------------------------------------
if ! command -v haproxy >/dev/null; then
  skip e "haproxy not found: haproxy affinity test not run (the alternative balancer)"
elif [ -z "$server" ] || [ ! -x "$server" ] || ! /usr/bin/python3 -c 'import grpc' 2>/dev/null; then
  skip e "relayplan-server or python3-grpcio missing: haproxy affinity test not run"
else
  if /usr/bin/python3 "$here/affinity_test.py" --server "$server" \
       --haproxy-conf "$repo/deploy/haproxy/local.cfg" --timeout 45 >"$work/affinity-haproxy.out" 2>&1; then
    pass "e affinity:"; sed 's/^/      /' "$work/affinity-haproxy.out"
  else
    fail e "affinity (haproxy):"; sed 's/^/      /' "$work/affinity-haproxy.out"
  fi
fi

echo "deploy check: ${#failed[@]} failed, ${#skipped[@]} skipped"
[ "${#failed[@]}" -eq 0 ] || exit 1
if [ "${#skipped[@]}" -gt 0 ] && [ "${RELAYPLAN_DEPLOY_STRICT:-0}" = 1 ]; then
  echo "deploy check: RELAYPLAN_DEPLOY_STRICT=1 and parts were skipped"; exit 1
fi
[ "$passed" -gt 0 ] || exit 77
