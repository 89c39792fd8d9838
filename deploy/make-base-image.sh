#!/usr/bin/env bash
# Builds docker.io/library/debian:bookworm-slim locally with debootstrap and imports it
# into podman, for machines that cannot reach a container registry. The Dockerfile stays
# unchanged: with a real registry the same name is simply pulled.
# Skips the work when the image already exists. Needs root, debootstrap and podman.
# Environment: EVASION_DEBIAN_MIRROR (default: the first deb.debian.org-style URI in apt's
# sources, else http://deb.debian.org/debian).
set -euo pipefail

image=docker.io/library/debian:bookworm-slim
if podman image exists "$image"; then
  echo "make-base-image: $image already exists"
  exit 0
fi

mirror="${EVASION_DEBIAN_MIRROR:-}"
if [[ -z "$mirror" ]]; then
  mirror="$(grep -hE '^(URIs:|deb )' /etc/apt/sources.list.d/*.sources /etc/apt/sources.list \
              2>/dev/null | grep -oE 'https?://[^ ]*/debian/?$' | head -1 || true)"
  mirror="${mirror:-http://deb.debian.org/debian}"
fi

rootfs="$(mktemp -d -t evasion-rootfs.XXXXXX)"
trap 'rm -rf "$rootfs"' EXIT
echo "make-base-image: debootstrap bookworm from $mirror"
debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
# Same apt sources as the official image: the release, its updates and security.
rm -f "$rootfs/etc/apt/sources.list"
cat >"$rootfs/etc/apt/sources.list.d/debian.sources" <<SOURCES
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: ${mirror%/debian*}/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
# Keep the image small, as the official slim image does.
rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
tar -C "$rootfs" -c . | podman import - "$image" >/dev/null
echo "make-base-image: imported $image"
