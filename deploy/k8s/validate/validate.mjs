// SPDX-License-Identifier: Apache-2.0
// Offline validation of deploy/k8s: every YAML document of every manifest is checked
// against the Kubernetes OpenAPI schema of its apiVersion/kind (the npm package
// kubernetes-models, pinned in package-lock.json); kustomization.yaml must list exactly the
// manifests of the directory but experiment-job.yaml (applied on its own). A self-test
// first shows that the validator rejects wrong types and values. Limit: the schemas allow
// unknown fields (a misspelt key is not caught here; docs/deploy.md).
// Usage: node validate.mjs [DIR]   (DIR defaults to deploy/k8s). Exit 1 on any error.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import YAML from "yaml";

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = path.resolve(process.argv[2] ?? path.join(here, ".."));
const standalone = new Set(["experiment-job.yaml"]);
let errors = 0;
const fail = (where, message) => {
  console.error(`${where}: ${message}`);
  errors++;
};

// apiVersion "apps/v1" -> module kubernetes-models/apps/v1, export Kind.
async function modelFor(apiVersion, kind) {
  try {
    return (await import(`kubernetes-models/${apiVersion}`))[kind] ?? null;
  } catch (e) {
    return null;
  }
}

async function validate(doc) {
  const Model = await modelFor(doc.apiVersion, doc.kind);
  if (!Model) return `no schema for apiVersion ${doc.apiVersion} kind ${doc.kind}`;
  try {
    new Model(doc).validate();
    return null;
  } catch (e) {
    return (e.errors ?? [e]).map((x) => `${x.instancePath ?? ""} ${x.message}`).join("; ");
  }
}

// Self-test: the validator must reject these.
for (const [what, bad] of [
  ["a string replica count", { apiVersion: "apps/v1", kind: "Deployment", metadata: { name: "x" },
    spec: { replicas: "three", selector: {}, template: {} } }],
  ["a Service port without its number", { apiVersion: "v1", kind: "Service",
    metadata: { name: "x" }, spec: { ports: [{ name: "http" }] } }],
  ["a gRPC probe with a named port (gRPC probes take numbers only)", { apiVersion: "v1", kind: "Pod", metadata: { name: "x" },
    spec: { containers: [{ name: "c", readinessProbe: { grpc: { port: "grpc" } } }] } }],
]) {
  const error = await validate(bad);
  if (error === null || error.startsWith("no schema")) {
    fail("self-test", `the validator accepted ${what} (${error})`);
  } else {
    console.log(`ok  self-test: rejects ${what}: ${error}`);
  }
}

const files = fs.readdirSync(dir).filter((f) => f.endsWith(".yaml")).sort();
const manifests = files.filter((f) => f !== "kustomization.yaml");
let documents = 0;
for (const file of manifests) {
  const text = fs.readFileSync(path.join(dir, file), "utf8");
  for (const [i, d] of YAML.parseAllDocuments(text).entries()) {
    const where = `${file} document ${i + 1}`;
    if (d.errors.length) {
      fail(where, `YAML: ${d.errors[0].message}`);
      continue;
    }
    const doc = d.toJS();
    if (doc === null) continue;
    const error = await validate(doc);
    if (error) fail(where, `${doc.kind}/${doc.metadata?.name}: ${error}`);
    else console.log(`ok  ${where}: ${doc.apiVersion} ${doc.kind}/${doc.metadata.name}`);
    documents++;
  }
}

const kustomization = YAML.parse(fs.readFileSync(path.join(dir, "kustomization.yaml"), "utf8"));
const listed = [...(kustomization.resources ?? [])].sort();
const want = manifests.filter((f) => !standalone.has(f));
if (JSON.stringify(listed) !== JSON.stringify(want)) {
  fail("kustomization.yaml", `resources ${JSON.stringify(listed)}, want ${JSON.stringify(want)}`);
} else {
  console.log(`ok  kustomization.yaml lists exactly the ${want.length} manifests`);
}
if (errors) {
  console.error(`k8s validate: ${errors} error(s)`);
  process.exit(1);
}
console.log(`k8s validate: ${documents} documents in ${manifests.length} files valid`);
