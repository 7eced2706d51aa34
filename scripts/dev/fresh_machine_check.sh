#!/usr/bin/env bash
# Developer check: runs the README's commands in a clean Debian 12 root (debootstrap minbase,
# chroot), so a missing entry in deps/debian-packages.txt shows up. Needs root and debootstrap
# (apt-get install debootstrap).
#   scripts/dev/fresh_machine_check.sh [BASE_DIR] [COMMAND...]
# BASE_DIR keeps a pristine minbase root to copy from (made on first use); COMMAND defaults to
# "make test". The checkout is cloned from HEAD, so only committed files take part.
set -euo pipefail
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
base=${1:-/var/tmp/edwa-bookworm-minbase}
shift || true
cmd=${*:-make test}
if [ ! -x "$base/bin/bash" ]; then
  debootstrap --variant=minbase bookworm "$base" http://deb.debian.org/debian
fi
root=$(mktemp -d /var/tmp/edwa-fresh-XXXXXX)
cp -a "$base/." "$root/"
cp /etc/resolv.conf "$root/etc/resolv.conf"
# debootstrap writes no /etc/hosts; every installed Debian machine (installer, cloud image,
# container runtime) has one, and roslaunch resolves "localhost" through it.
[ -e "$root/etc/hosts" ] || printf '127.0.0.1\tlocalhost\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' > "$root/etc/hosts"
git clone -q "$repo" "$root/src/energy_dwa_local_planner"
# CI's layout: ../shared beside the checkout (the navigation snapshot for the move_base tests).
# EDWA_FRESH_NO_SHARED=1 leaves it out, to check a user's plain clone.
if [ -d "$repo/../shared" ] && [ -z "${EDWA_FRESH_NO_SHARED:-}" ]; then cp -a "$repo/../shared" "$root/src/shared"; fi
mount -t proc proc "$root/proc"
mount --bind /dev "$root/dev"
trap 'umount "$root/dev" "$root/proc" 2>/dev/null || true' EXIT
# `make` itself is the one prerequisite of the README's commands (Debian's make package).
chroot "$root" /bin/bash -c "apt-get update -q >/dev/null && apt-get install -y -q make >/dev/null"
start=$(date +%s)
set +e
chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  /bin/bash -c "cd /src/energy_dwa_local_planner && $cmd"
rc=$?
echo "fresh_machine_check: '$cmd' exited $rc after $(( $(date +%s) - start )) s in $root"
exit $rc
