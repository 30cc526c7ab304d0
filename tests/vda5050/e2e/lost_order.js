// A stand-in fleet for run_e2e.sh's lost-order step: it publishes one VDA
// 5050 2.0 state per vehicle of DIR (the first orders of relayctl plan
// --vda5050-out) so that relayplan-dispatch sends its first orders, then
// keeps reporting, for the first vehicle only, that it has no order (as if
// the QoS 0 order had been lost). Passes (exit 0, one JSON line) when the
// dispatcher sends that vehicle its order again, unchanged but for the
// header, and every other vehicle exactly one order; exit 1 otherwise or
// after 20 s.
// usage: node lost_order.js --broker-port P --interface NAME --manufacturer NAME --orders DIR
"use strict";

const fs = require("fs");
const path = require("path");
const mqtt = require("mqtt");

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].slice(2)] = process.argv[i + 1];
const prefix = `${args["interface"]}/v2/${args["manufacturer"]}`;
const vehicles = fs.readdirSync(args["orders"]).filter(f => f.endsWith(".json")).sort()
  .map(f => JSON.parse(fs.readFileSync(path.join(args["orders"], f), "utf8")));
const lost = vehicles[0].serialNumber;

let headerId = 0;
function state(order, orderId) {
  const start = order.nodes[0];
  return JSON.stringify({
    headerId: headerId++, timestamp: new Date().toISOString(), version: "2.0.0",
    manufacturer: args["manufacturer"], serialNumber: order.serialNumber,
    orderId, orderUpdateId: 0, lastNodeId: start.nodeId, lastNodeSequenceId: 0,
    nodeStates: [], edgeStates: [], driving: false, actionStates: [],
    agvPosition: { x: start.nodePosition.x, y: start.nodePosition.y, theta: start.nodePosition.theta,
                   mapId: start.nodePosition.mapId, positionInitialized: true },
    batteryState: { batteryCharge: 100, charging: false }, operatingMode: "AUTOMATIC", errors: [],
    safetyState: { eStop: "NONE", fieldViolation: false },
  });
}

const received = new Map();  // serial -> orders without header
const client = mqtt.connect(`mqtt://127.0.0.1:${args["broker-port"]}`, { clientId: `relayplan-lost-${process.pid}` });
const finish = (ok, detail) => {
  console.log(JSON.stringify({ ok, lost_vehicle: lost, ...detail }));
  client.end(true);
  process.exit(ok ? 0 : 1);
};
setTimeout(() => finish(false, { why: "timeout", orders: Object.fromEntries([...received].map(([k, v]) => [k, v.length])) }),
           20000);
client.on("connect", () => {
  client.subscribe(`${prefix}/+/order`, { qos: 0 }, () => {
    for (const order of vehicles) client.publish(`${prefix}/${order.serialNumber}/state`, state(order, ""));
    setInterval(() => client.publish(`${prefix}/${lost}/state`, state(vehicles[0], "")), 1000);
  });
});
client.on("message", (topic, payload) => {
  const { headerId: _h, timestamp: _t, ...order } = JSON.parse(payload.toString());
  if (!received.has(order.serialNumber)) received.set(order.serialNumber, []);
  received.get(order.serialNumber).push(order);
  const again = received.get(lost);
  if (again && again.length >= 2) {
    const same = JSON.stringify(again[0]) === JSON.stringify(again[1]);
    const others = vehicles.slice(1).every(v => (received.get(v.serialNumber) || []).length === 1);
    finish(same && others, { resent_identical: same, others_got_one: others });
  }
});
