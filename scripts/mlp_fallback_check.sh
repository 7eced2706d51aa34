#!/usr/bin/env bash
# The MLP kernel's run-time selection on CPUs this machine is not: runs test_mlp_evaluator and
# test_mlp_golden under QEMU's user-mode emulator as a Nehalem (SSE4.2, no AVX: only `generic`)
# and a Haswell (AVX2 + FMA, no AVX-512: `generic` and `avx2`), and shows which kernels each CPU
# gets. Needs qemu-user (Debian: apt-get install qemu-user); says so and stops without it.
# Not part of make test: it emulates, so it takes about a minute.
set -euo pipefail
source "$(dirname "$0")/env.sh"
ws_setup
bin="$WS/devel/lib/$PKG"
if ! command -v qemu-x86_64 > /dev/null; then
  echo "mlp_fallback_check: qemu-x86_64 not found (apt-get install qemu-user); nothing checked"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# QEMU's warnings of CPUID bits it cannot emulate (pcid, x2apic, ...) go to stderr, dropped here.
for cpu in Nehalem Haswell; do
  echo "== qemu-x86_64 -cpu $cpu"
  qemu-x86_64 -cpu "$cpu" "$bin/mlp_bench" --batches 100 --seconds 0.05 --out-dir "$tmp" 2> /dev/null | grep 'kernels this CPU runs'
  qemu-x86_64 -cpu "$cpu" "$bin/test_mlp_evaluator" 2> /dev/null | tail -1
  qemu-x86_64 -cpu "$cpu" "$bin/test_mlp_golden" 2> /dev/null | tail -1
done
