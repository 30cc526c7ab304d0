#!/usr/bin/env bash
# The default scenario over HTTP/JSON with curl (relayplan-server --http_listen).
# usage: examples/curl/plan.sh [HOST:PORT]       (default 127.0.0.1:8080)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
server="${1:-127.0.0.1:8080}"

# 1. The whole request, grid included (the server caches the grid by digest).
curl -sS --fail-with-body -X POST "http://$server/v1/planDeployment" \
  -H 'Content-Type: application/json' -H 'grpc-timeout: 60S' \
  --data-binary @"$here/office_plan_request.json" -o plan.json
echo "plan.json: $(wc -c < plan.json) bytes"

# 2. Later calls name the map by its digest only (64 hex digits).
curl -sS --fail-with-body -X POST "http://$server/v1/planDeployment?timeout=60s" \
  -H 'Content-Type: application/json' --data-binary @"$here/office_plan_by_digest.json" -o plan_by_digest.json
grep -o '"mission_time_s":[0-9.]*' plan_by_digest.json | tail -1

# 3. A bad request answers 400 with a google.rpc.Status naming the fields.
status=$(curl -sS -o error.json -w '%{http_code}' -X POST "http://$server/v1/planDeployment" \
  -H 'Content-Type: application/json' -d '{"map":{"digest":"'"$(printf 'ab%.0s' {1..32})"'"},"goals":[]}')
echo "bad request: HTTP $status $(head -c 200 error.json)"
