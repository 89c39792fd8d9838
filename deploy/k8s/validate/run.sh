#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CI step: validates deploy/k8s offline. Installs the pinned validator (npm ci, from
# package-lock.json) into deploy/k8s/validate/node_modules, checks every manifest against the
# Kubernetes OpenAPI schemas and the kustomization's file list, and renders the
# kustomization with `kubectl kustomize` when a kubectl is installed. Debian 12 packages no
# kustomize; without kubectl the render is skipped (said so in the output), and the file
# list check above is what stands in for it.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
npm ci --no-audit --no-fund --loglevel=error
node validate.mjs "$here/.."
if command -v kubectl >/dev/null 2>&1; then
  out="$(kubectl kustomize "$here/..")"
  kinds="$(grep -c '^kind:' <<<"$out")"
  [[ "$kinds" == 8 ]] || { echo "kubectl kustomize rendered $kinds objects, want 8" >&2; exit 1; }
  echo "kubectl kustomize: $kinds objects rendered ($(kubectl version --client 2>/dev/null | head -1))"
else
  echo "kubectl not installed: kustomization rendered by nobody (file list checked above)"
fi
