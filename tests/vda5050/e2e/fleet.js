// Virtual VDA 5050 2.0 vehicles for the relayplan-dispatch end-to-end test
// (run_e2e.sh), and the check of every order message on the broker.
//
// usage: node fleet.js --broker-port P --interface NAME --manufacturer NAME
//          --orders DIR --plan PLAN.json --speed V --time-lapse K --slow-every N --seed S
//          --report FILE
// - one AgvController + VirtualAgvAdapter (vda-5050-lib) per DIR/*.json (the
//   first orders written by `relayctl plan --vda5050-out`), placed on the
//   order's first node; every N-th vehicle (N > 0) is slow: per edge a speed
//   drawn uniformly from [0.5 V, 0.9 V]; the others drive at V;
// - a monitor client subscribed to <interface>/v2/<manufacturer>/+/order
//   checks every order the dispatcher publishes with the library's VDA 5050
//   2.0 validator (validateOrder), every state with validateState, and, from
//   the positions the vehicles report, that every vehicle of a service's
//   chain stands still on its post from the state in which the visitor
//   reports the service action RUNNING until the one reporting it FINISHED
//   (--plan: relayctl plan --json output; action ids "t<task>.serve");
// - on SIGTERM it writes FILE (JSON: orders seen, invalid orders with the
//   validator's errors, order errors the vehicles reported, slow vehicles)
//   and exits 0.
// Also: node fleet.js --validate-files DIR  (exit 1 when an order file fails
// the validator).
"use strict";

const fs = require("fs");
const path = require("path");
const mqtt = require("mqtt");
const { AgvController, VirtualAgvAdapter } = require("vda-5050-lib");
const validators = require("vda-5050-lib/common/vda-5050-validators-2.0.js");

function parseArgs(argv) {
  const args = {};
  for (let i = 2; i < argv.length; i += 2) {
    if (!argv[i].startsWith("--") || i + 1 >= argv.length) throw new Error(`bad argument ${argv[i]}`);
    args[argv[i].slice(2)] = argv[i + 1];
  }
  return args;
}

function readOrders(dir) {
  return fs.readdirSync(dir).filter(f => f.endsWith(".json")).sort().map(f => {
    const order = JSON.parse(fs.readFileSync(path.join(dir, f), "utf8"));
    return { file: f, order };
  });
}

function validateFiles(dir) {
  let bad = 0;
  const orders = readOrders(dir);
  for (const { file, order } of orders) {
    if (!validators.validateOrder(order)) {
      bad++;
      console.error(`${file}: ${JSON.stringify(validators.validateOrder.errors)}`);
    }
  }
  console.log(JSON.stringify({ files: orders.length, invalid: bad }));
  process.exit(bad === 0 && orders.length > 0 ? 0 : 1);
}

// A small deterministic generator (mulberry32), one per vehicle.
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

async function main() {
  const args = parseArgs(process.argv);
  if (args["validate-files"]) return validateFiles(args["validate-files"]);
  const brokerUrl = `mqtt://127.0.0.1:${args["broker-port"]}`;
  const interfaceName = args["interface"];
  const manufacturer = args["manufacturer"];
  const speed = Number(args["speed"]);
  const timeLapse = Number(args["time-lapse"]);
  const slowEvery = Number(args["slow-every"] || 0);
  const seed = Number(args["seed"] || 1);
  const orders = readOrders(args["orders"]);
  const plan = JSON.parse(fs.readFileSync(args["plan"], "utf8")).plan;
  // actionId -> the service's chain (serial = robot id), and its progress.
  const services = new Map();
  for (const service of plan.services) {
    services.set(`t${service.task_index}.serve`, {
      goal: service.goal_id, visitor: service.robot_id, state: "pending",
      chain: service.chain.map(link => ({ serial: link.robot_id, x: link.position.x || 0, y: link.position.y || 0 })),
    });
  }
  const lastSeen = new Map();  // serial -> {x, y, driving}

  const report = {
    vehicles: orders.length, slow_vehicles: [], orders_seen: 0, order_updates_seen: 0, invalid_orders: [],
    states_seen: 0, invalid_states: 0, vehicle_errors: [], max_order_update_id: {},
    services_total: services.size, services_checked: 0, services_seen_finished: 0, chain_violations: [],
  };
  const onPost = (link, where) => {
    const seen = lastSeen.get(link.serial);
    if (!seen || seen.driving || Math.hypot(seen.x - link.x, seen.y - link.y) > 0.01) {
      return `${link.serial} not standing on (${link.x}, ${link.y}) ${where}: ${JSON.stringify(seen)}`;
    }
    return "";
  };
  const checkChains = (serial, object) => {
    for (const a of object.actionStates || []) {
      const service = services.get(a.actionId);
      if (!service || service.visitor !== serial) continue;
      if (a.actionStatus === "RUNNING" && service.state === "pending") {
        service.state = "running";
        report.services_checked++;
        for (const link of service.chain) {
          const v = onPost(link, `when ${a.actionId} (goal ${service.goal}) starts`);
          if (v) report.chain_violations.push(v);
        }
      } else if (a.actionStatus === "FINISHED" && service.state !== "finished") {
        if (service.state === "pending") report.chain_violations.push(`${a.actionId}: FINISHED, never seen RUNNING`);
        service.state = "finished";
        report.services_seen_finished++;
        for (const link of service.chain) {
          const v = onPost(link, `when ${a.actionId} (goal ${service.goal}) ends`);
          if (v) report.chain_violations.push(v);
        }
      }
    }
    // A chain vehicle that moves while a service it carries runs.
    for (const [actionId, service] of services) {
      if (service.state !== "running") continue;
      for (const link of service.chain) {
        if (link.serial !== serial) continue;
        const v = onPost(link, `while ${actionId} (goal ${service.goal}) runs`);
        if (v) report.chain_violations.push(v);
      }
    }
  };
  const monitor = mqtt.connect(brokerUrl, { clientId: `relayplan-e2e-monitor-${process.pid}` });
  await new Promise((resolve, reject) => { monitor.once("connect", resolve); monitor.once("error", reject); });
  await new Promise((resolve, reject) => monitor.subscribe(
    [`${interfaceName}/v2/${manufacturer}/+/order`, `${interfaceName}/v2/${manufacturer}/+/state`],
    { qos: 0 }, err => (err ? reject(err) : resolve())));
  monitor.on("message", (topic, payload) => {
    let object;
    try {
      object = JSON.parse(payload.toString());
    } catch (e) {
      report.invalid_orders.push({ topic, error: `not JSON: ${e}` });
      return;
    }
    if (topic.endsWith("/order")) {
      report.orders_seen++;
      if (object.orderUpdateId > 0) report.order_updates_seen++;
      report.max_order_update_id[object.serialNumber] =
        Math.max(report.max_order_update_id[object.serialNumber] || 0, object.orderUpdateId);
      if (!validators.validateOrder(object)) {
        report.invalid_orders.push({ topic, errors: validators.validateOrder.errors });
      }
    } else {
      report.states_seen++;
      if (!validators.validateState(object)) report.invalid_states++;
      if (object.agvPosition) {
        lastSeen.set(object.serialNumber, { x: object.agvPosition.x, y: object.agvPosition.y, driving: object.driving });
      }
      checkChains(object.serialNumber, object);
      for (const e of object.errors || []) {
        const key = `${object.serialNumber}: ${e.errorType}: ${e.errorDescription}`;
        if (!report.vehicle_errors.includes(key)) report.vehicle_errors.push(key);
      }
    }
  });

  const controllers = [];
  orders.forEach(({ order }, index) => {
    const start = order.nodes[0];
    const adapterOptions = {
      initialPosition: {
        mapId: start.nodePosition.mapId, x: start.nodePosition.x, y: start.nodePosition.y,
        theta: start.nodePosition.theta, lastNodeId: start.nodeId,
      },
      timeLapse,
      // A tick of 0.1 s wall: a node is reported at most one tick late.
      tickRate: 10,
    };
    if (slowEvery > 0 && index % slowEvery === slowEvery - 1) {
      const draw = random(seed * 1000 + index);
      adapterOptions.vehicleSpeedDistribution = () => [speed * (0.5 + 0.4 * draw()), speed * 0.7];
      report.slow_vehicles.push(order.serialNumber);
    } else {
      adapterOptions.vehicleSpeed = speed;
    }
    const controller = new AgvController(
      { manufacturer, serialNumber: order.serialNumber },
      { interfaceName, transport: { brokerUrl }, vdaVersion: "2.0.0" },
      { agvAdapterType: VirtualAgvAdapter, publishStateInterval: 2000, publishVisualizationInterval: 0 },
      adapterOptions);
    controllers.push(controller);
  });
  await Promise.all(controllers.map(c => c.start()));
  console.log(`fleet: ${controllers.length} vehicles online (${report.slow_vehicles.length} slow)`);

  let stopping = false;
  const stop = async () => {
    if (stopping) return;
    stopping = true;
    await Promise.all(controllers.map(c => c.stop().catch(() => undefined)));
    monitor.end(true);
    fs.writeFileSync(args["report"], JSON.stringify(report, null, 1));
    process.exit(0);
  };
  process.on("SIGTERM", stop);
  process.on("SIGINT", stop);
}

main().catch(err => {
  console.error(`fleet: ${err.stack || err}`);
  process.exit(1);
});
