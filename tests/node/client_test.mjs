// SPDX-License-Identifier: Apache-2.0
// A client in another language, from the schema alone: @grpc/proto-loader loads
// proto/evasion/v1/evasion.proto with the include folders proto and proto/third_party and
// nothing else, and @grpc/grpc-js calls the real evasion-server at EVASION_GRPC_TARGET.
// Checks a ComputeStrategy answer (the README's example) and an INVALID_ARGUMENT whose
// google.rpc.BadRequest detail names the field (decoded with protobufjs from the vendored
// google/rpc protos). Run by node_client_test.py, which starts the server.
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import grpc from "@grpc/grpc-js";
import protoLoader from "@grpc/proto-loader";
import protobuf from "protobufjs";

const here = path.dirname(fileURLToPath(import.meta.url));
const protoDir = process.env.EVASION_PROTO_DIR ?? path.join(here, "..", "..", "proto");
const includeDirs = [protoDir, path.join(protoDir, "third_party")];
const target = process.env.EVASION_GRPC_TARGET;
assert.ok(target, "EVASION_GRPC_TARGET (host:port of the server) must be set");

const definition = protoLoader.loadSync("evasion/v1/evasion.proto", {
  includeDirs, keepCase: true, longs: String, enums: String, defaults: true, oneofs: true,
});
const pkg = grpc.loadPackageDefinition(definition);
const Service = pkg.evasion.v1.EvasionService;
assert.ok(Service, "evasion.v1.EvasionService missing from the loaded schema");
for (const m of ["ComputeStrategy", "InterceptTime", "UpperBound", "CaptureTour", "PlanCapture"]) {
  assert.ok(Service.service[m], `method ${m} missing from the loaded schema`);
}
const client = new Service(target, grpc.credentials.createInsecure());
const deadline = () => new Date(Date.now() + 5000);
const call = (method, request) => new Promise((resolve, reject) => {
  client[method](request, { deadline: deadline() }, (err, res) => (err ? reject(err) : resolve(res)));
});

// The README's example: two evaders, EXACT by default; both at u_max, total 15.
const res = await call("ComputeStrategy", {
  pursuer: { x: 0, y: 0 }, evaders: [{ x: 1, y: 2 }, { x: -1, y: 3 }], u_min: 0.2, u_max: 0.6,
});
assert.ok(Math.abs(res.total_time - 15) < 1e-9, `total_time ${res.total_time}, want 15`);
assert.deepEqual(res.speeds.map((v) => Number(v.toFixed(12))), [0.6, 0.6]);
assert.equal(res.algorithm_used, "ALGORITHM_EXACT");
assert.equal(res.proven_optimal, true);
assert.equal(res.intercepts.length, 2);
console.log(`ComputeStrategy: total_time ${res.total_time}, speeds ${res.speeds}, ${res.algorithm_used}`);

// An error about one field: INVALID_ARGUMENT, the message names the field and the limit,
// and grpc-status-details-bin carries google.rpc.Status with a BadRequest for u_max.
const root = new protobuf.Root();
root.resolvePath = (origin, target) =>
  includeDirs.map((dir) => path.join(dir, target)).find((p) => fs.existsSync(p)) ??
  protobuf.util.path.resolve(origin, target);
root.loadSync(["google/rpc/status.proto", "google/rpc/error_details.proto"], { keepCase: true });
const Status = root.lookupType("google.rpc.Status");
const BadRequest = root.lookupType("google.rpc.BadRequest");

let err;
try {
  await call("ComputeStrategy", { evaders: [{ x: 1, y: 2 }], u_min: 0.2, u_max: 1.2 });
} catch (e) {
  err = e;
}
assert.ok(err, "u_max = 1.2 was accepted");
assert.equal(err.code, grpc.status.INVALID_ARGUMENT, `code ${err.code}: ${err.details}`);
assert.equal(err.details, "u_max must be < 1 (got 1.2)");
const bin = err.metadata.get("grpc-status-details-bin");
assert.equal(bin.length, 1, "no grpc-status-details-bin trailer");
const status = Status.decode(bin[0]);
assert.equal(status.code, grpc.status.INVALID_ARGUMENT);
assert.equal(status.details.length, 1);
assert.equal(status.details[0].type_url, "type.googleapis.com/google.rpc.BadRequest");
const bad = BadRequest.decode(status.details[0].value);
assert.equal(bad.field_violations.length, 1);
assert.equal(bad.field_violations[0].field, "u_max");
assert.equal(bad.field_violations[0].description, "u_max must be < 1 (got 1.2)");
console.log(`error: ${grpc.status[err.code]} "${err.details}", BadRequest field ${bad.field_violations[0].field}`);
client.close();
console.log("node client: OK");
