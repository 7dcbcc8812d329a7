#!/usr/bin/env bash
# Install the Debian packages pfcell needs that this machine lacks (--slurm: those of the Slurm
# test).  Idempotent: packages already present are skipped and apt is not touched when
# nothing is missing.
set -euo pipefail
# libopenblas0-pthread becomes the system BLAS (update-alternatives, higher priority than the
# reference BLAS): UMFPACK's dense kernels run 2-2.6 times faster with it (make bench,
# reports/bench/stokes_summary.dat), so it is the documented default.  libblas3 and liblapack3, the
# reference builds, are for make verify-machines (verify/machines.sh) and make bench's comparison.
pkgs=(build-essential cmake pkg-config libsuitesparse-dev libhdf5-dev libgsl-dev
      check libsubunit-dev libinih-dev gnuplot-nox libopenblas0-pthread libblas3 liblapack3)
# --slurm: instead, a single-node Slurm and munge for the Slurm test of the ensemble runner
# (reproduce/test_slurm.sh, ctest label full, make verify-full); no service is started (the test
# starts its own daemons in a temporary directory), and make test does not need them
if [ "${1:-}" = --slurm ]; then pkgs=(slurm-wlm munge); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
