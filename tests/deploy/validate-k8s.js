// Validates rendered Kubernetes manifests (multi-document YAML on stdin or in
// argv[2]) offline: every object against its kubernetes-models@4.5.1 JSON
// schema, then the project's own deployment rules (DESIGN.md "Service",
// "Scale-out"). Exit 0 when all pass, 1 with one line per problem otherwise.
// Run by tests/deploy/check.sh with NODE_PATH pointing at the npm cache.
'use strict';
const fs = require('fs');
const YAML = require('yaml');

const text = fs.readFileSync(process.argv[2] || 0, 'utf8');
const docs = YAML.parseAllDocuments(text);
const problems = [];
const objects = [];
for (const doc of docs) {
  if (doc.errors.length) {
    for (const e of doc.errors) problems.push(`YAML: ${e.message}`);
    continue;
  }
  const obj = doc.toJS();
  if (obj !== null && obj !== undefined) objects.push(obj);
}

// --- schema -------------------------------------------------------------------
for (const obj of objects) {
  const where = `${obj.kind}/${obj.metadata && obj.metadata.name}`;
  let Model;
  try {
    Model = require(`kubernetes-models/${obj.apiVersion}/${obj.kind}`)[obj.kind];
  } catch (e) {
    problems.push(`${where}: no schema for apiVersion ${obj.apiVersion} kind ${obj.kind}`);
    continue;
  }
  try {
    new Model(obj).validate();
  } catch (e) {
    const details = (e.errors || []).map((x) => `${x.instancePath || '/'} ${x.message}`);
    problems.push(`${where}: ${details.length ? details.join('; ') : e.message}`);
  }
}

// --- project rules -------------------------------------------------------------
const byKind = (kind) => objects.filter((o) => o.kind === kind);
const find = (kind, name) => objects.find((o) => o.kind === kind && o.metadata.name === name);
const matches = (selector, labels) =>
  Object.entries(selector || {}).every(([k, v]) => (labels || {})[k] === v);
const rule = (ok, message) => { if (!ok) problems.push(`rule: ${message}`); };
const flag = (args, name) => {
  const a = (args || []).find((x) => x.startsWith(`--${name}=`));
  return a === undefined ? undefined : a.slice(name.length + 3);
};

const planner = find('Deployment', 'relayplan');
rule(planner, 'Deployment relayplan is missing');
if (planner) {
  const pod = planner.spec.template.spec;
  const c = pod.containers.find((x) => x.name === 'relayplan-server');
  rule(c, 'container relayplan-server is missing');
  rule(planner.spec.replicas >= 2, 'relayplan needs at least 2 replicas');
  if (c) {
    for (const p of ['readinessProbe', 'livenessProbe']) {
      rule(c[p] && c[p].grpc && c[p].grpc.port === 50051, `${p} must be a native grpc probe on 50051`);
    }
    const delay = Number(flag(c.args, 'drain_delay_s') ?? 1);
    const grace = Number(flag(c.args, 'drain_grace_s') ?? 10);
    rule(pod.terminationGracePeriodSeconds > delay + grace,
      `terminationGracePeriodSeconds ${pod.terminationGracePeriodSeconds} <= drain_delay_s + drain_grace_s = ${delay + grace}`);
    rule(!(c.lifecycle && c.lifecycle.preStop), 'no preStop hook: the server drains on SIGTERM itself');
    rule(flag(c.args, 'listen') === '0.0.0.0:50051', '--listen=0.0.0.0:50051 expected');
    rule(flag(c.args, 'metrics_listen') === '0.0.0.0:9464', '--metrics_listen=0.0.0.0:9464 expected');
    const sc = c.securityContext || {};
    rule(sc.allowPrivilegeEscalation === false, 'allowPrivilegeEscalation must be false');
    rule(sc.readOnlyRootFilesystem === true, 'readOnlyRootFilesystem must be true');
    rule(sc.runAsNonRoot === true || (pod.securityContext || {}).runAsNonRoot === true, 'runAsNonRoot must be true');
    rule(c.resources && c.resources.requests && c.resources.limits && c.resources.limits.memory,
      'resources: requests and a memory limit expected');
    const ann = planner.spec.template.metadata.annotations || {};
    rule(ann['prometheus.io/scrape'] === 'true' && ann['prometheus.io/port'] === '9464', 'prometheus annotations expected');
    // The cache bound must fit in the memory limit with room to spare.
    const mem = String(c.resources.limits.memory);
    const units = { Ki: 2 ** 10, Mi: 2 ** 20, Gi: 2 ** 30 };
    const m = mem.match(/^(\d+)(Ki|Mi|Gi)$/);
    const cache = Number(flag(c.args, 'cache_bytes') ?? 512 * 2 ** 20) + Number(flag(c.args, 'map_cache_bytes') ?? 256 * 2 ** 20);
    rule(m && cache < 0.75 * Number(m[1]) * units[m[2]], `cache_bytes + map_cache_bytes (${cache}) must stay below 75% of the memory limit ${mem}`);
  }
  const labels = planner.spec.template.metadata.labels;
  rule(matches(planner.spec.selector.matchLabels, labels), 'Deployment selector does not match its pod labels');
  const headless = byKind('Service').find((s) => s.spec.clusterIP === 'None' && matches(s.spec.selector, labels));
  rule(headless, 'a headless Service selecting the planner pods is missing');
  if (headless) {
    rule(headless.spec.ports.some((p) => p.port === 50051 && p.appProtocol === 'kubernetes.io/h2c'), 'headless Service: grpc port 50051 (h2c)');
  }
  const pdb = byKind('PodDisruptionBudget').find((p) => matches(p.spec.selector.matchLabels, labels));
  rule(pdb, 'a PodDisruptionBudget selecting the planner pods is missing');

  // The balancer: nginx config in a ConfigMap, hashing x-map-digest onto the headless Service.
  const lb = find('Deployment', 'relayplan-lb');
  rule(lb, 'Deployment relayplan-lb is missing');
  if (lb && headless) {
    const vol = lb.spec.template.spec.volumes.find((v) => v.configMap);
    const cm = vol && find('ConfigMap', vol.configMap.name);
    rule(cm, `ConfigMap ${vol && vol.configMap.name} mounted by relayplan-lb is not rendered`);
    const conf = cm ? cm.data['nginx.conf'] || '' : '';
    rule(/hash\s+\$http_x_map_digest\s+consistent;/.test(conf), 'nginx.conf: hash $http_x_map_digest consistent; missing');
    rule(new RegExp(`server\\s+${headless.metadata.name}:50051`).test(conf), `nginx.conf: upstream must name ${headless.metadata.name}:50051`);
    rule(/client_max_body_size\s+64m;/.test(conf), 'nginx.conf: client_max_body_size 64m; missing');
    const lbLabels = lb.spec.template.metadata.labels;
    rule(byKind('Service').some((s) => s.metadata.name === 'relayplan-lb' && matches(s.spec.selector, lbLabels)),
      'Service relayplan-lb selecting the balancer pods is missing');
  }
}

if (problems.length) {
  for (const p of problems) console.error(`  ${p}`);
  console.error(`validate-k8s: ${problems.length} problem(s) in ${objects.length} object(s)`);
  process.exit(1);
}
console.log(`validate-k8s: ${objects.length} objects valid (${objects.map((o) => o.kind).join(', ')})`);
