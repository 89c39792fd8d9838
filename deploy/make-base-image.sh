#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds docker.io/library/debian:bookworm-slim locally with debootstrap and imports it
# into podman, for machines that cannot reach a container registry. The Dockerfile stays
# unchanged: with a real registry the same name is simply pulled.
# Skips the work when the image already exists. Needs root, debootstrap and podman.
# The archive is the one this machine's apt already uses: the first source for the suite
# bookworm in /etc/apt/sources.list.d/*.sources (deb822) or /etc/apt/sources.list, and the
# one for bookworm-security when there is one. This file names no archive host.
# Environment: EVASION_DEBIAN_MIRROR overrides the archive (a URI).
set -euo pipefail

image=docker.io/library/debian:bookworm-slim
if podman image exists "$image"; then
  echo "make-base-image: $image already exists"
  exit 0
fi

# Prints the URI of the first apt source (type deb) whose suites include $1.
apt_source_for() {
  local want="$1" f
  shopt -s nullglob
  for f in /etc/apt/sources.list.d/*.sources; do
    # deb822 stanzas are separated by blank lines; comments start with '#'.
    awk -v want="$want" '
      function flush() {
        if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " want " ") && uris != "") {
          split(uris, u, " "); print u[1]; found = 1; exit
        }
        types = ""; suites = ""; uris = ""
      }
      /^[ \t]*#/ { next }
      /^[ \t]*$/ { flush(); next }
      tolower($1) == "types:"  { $1 = ""; types = $0 }
      tolower($1) == "uris:"   { $1 = ""; uris = $0 }
      tolower($1) == "suites:" { $1 = ""; suites = $0 }
      END { if (!found) flush() }
    ' "$f" | head -1
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -r "$f" ]] || continue
    # deb [options] URI suite components...
    sed -E 's/\[[^]]*\]//' "$f" | awk -v want="$want" '$1 == "deb" && $3 == want { print $2; exit }'
  done
}

mirror="${EVASION_DEBIAN_MIRROR:-$(apt_source_for bookworm | head -1)}"
if [[ -z "$mirror" ]]; then
  echo "make-base-image: no apt source for the suite bookworm in" \
    "/etc/apt/sources.list.d/*.sources or /etc/apt/sources.list;" \
    "set EVASION_DEBIAN_MIRROR to a Debian archive URI" >&2
  exit 2
fi
security="$(apt_source_for bookworm-security | head -1)"
mirror="${mirror%/}"; security="${security%/}"

rootfs="$(mktemp -d -t evasion-rootfs.XXXXXX)"
trap 'rm -rf "$rootfs"' EXIT
echo "make-base-image: debootstrap bookworm from $mirror"
debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
# The same apt sources as this machine (and as the official image): the release, its
# updates and, when this machine has it, security.
rm -f "$rootfs/etc/apt/sources.list"
{
  printf 'Types: deb\nURIs: %s\nSuites: bookworm bookworm-updates\nComponents: main\n' "$mirror"
  printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
  if [[ -n "$security" ]]; then
    printf '\nTypes: deb\nURIs: %s\nSuites: bookworm-security\nComponents: main\n' "$security"
    printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
  fi
} >"$rootfs/etc/apt/sources.list.d/debian.sources"
# Keep the image small, as the official slim image does.
rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
tar -C "$rootfs" -c . | podman import - "$image" >/dev/null
echo "make-base-image: imported $image"
