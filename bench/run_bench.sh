#!/usr/bin/env bash
# run_bench.sh BUILD_DIR: run the benchmarks and write their tables and plots to reports/bench/.
#
# Each benchmark is a function bench_NAME below, listed in BENCHES; add new ones there.  Runs
# are strictly one after the other (the machine has 2 cores and other work runs beside).
#
# stokes: bench_stokes for every UMFPACK ordering (default, amd, metis, cholmod) with the
# reference BLAS and with OpenBLAS (single-threaded: OPENBLAS_NUM_THREADS=1).  OpenBLAS is
# selected per run with LD_LIBRARY_PATH only, never through the system alternatives; each table
# records the BLAS that was actually mapped (/proc/self/maps), and this script checks it.
# Where OpenBLAS is looked for: $OPENBLAS_DIR, /usr/lib/x86_64-linux-gnu/openblas-pthread
# (package libopenblas0-pthread), or a private copy unpacked under BUILD_DIR/openblas by
# `apt-get download` + `dpkg-deb -x` (no install, so the libblas.so.3 alternative, which an
# install in auto mode would switch to OpenBLAS, stays as it is).  Without it the OpenBLAS
# runs are skipped.
#
# Environment: BENCH_MAX_NDOF (default 200000), BENCH_ORDERINGS, BENCH_BLAS (ref openblas), BENCH_OUT,
# BENCHES (stokes adapt step), BENCH_STEP (quick or full; bench/step.sh).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
[ $# -ge 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd)
out=${BENCH_OUT:-$root/reports/bench}
mkdir -p "$out"

BENCHES=${BENCHES:-stokes adapt step}
BENCH_MAX_NDOF=${BENCH_MAX_NDOF:-200000}
BENCH_ORDERINGS=${BENCH_ORDERINGS:-default amd metis cholmod}
BENCH_BLAS=${BENCH_BLAS:-ref openblas}
OPENBLAS_THREADS=1
REF_BLAS_SO=/usr/lib/x86_64-linux-gnu/blas/libblas.so.3

log() { echo "[run_bench] $*" >&2; }

tmpdirs=()
trap 'rm -rf "${tmpdirs[@]}"' EXIT

# Atomic copy / move into the reports directory.
publish() { cp "$1" "$2.tmp" && mv -f "$2.tmp" "$2"; }

find_openblas() {
  local d
  for d in "${OPENBLAS_DIR:-}" /usr/lib/x86_64-linux-gnu/openblas-pthread \
           "$build/openblas/root/usr/lib/x86_64-linux-gnu/openblas-pthread"; do
    if [ -n "$d" ] && [ -e "$d/libblas.so.3" ]; then echo "$d"; return 0; fi
  done
  log "OpenBLAS not found; unpacking libopenblas0-pthread into $build/openblas (not installed)"
  ( mkdir -p "$build/openblas" && cd "$build/openblas" &&
    apt-get download libopenblas0-pthread >/dev/null 2>&1 &&
    dpkg-deb -x libopenblas0-pthread_*.deb root ) || return 1
  d=$build/openblas/root/usr/lib/x86_64-linux-gnu/openblas-pthread
  [ -e "$d/libblas.so.3" ] && echo "$d"
}

# run_blas BLAS CMD...: run CMD with the given BLAS selected through the loader path only.
run_blas() {
  local blas=$1; shift
  case $blas in
    ref) env -u OPENBLAS_NUM_THREADS LD_LIBRARY_PATH="$(dirname "$REF_BLAS_SO")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$@" ;;
    openblas) env LD_LIBRARY_PATH="$OPENBLAS_LIB${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
                  OPENBLAS_NUM_THREADS=$OPENBLAS_THREADS "$@" ;;
  esac
}

# check_blas BLAS FILE: the BLAS mapped in the run (header line blas_loaded) is the one asked for.
check_blas() {
  local loaded
  loaded=$(sed -n 's/^# blas_loaded: //p' "$2")
  case $1 in
    ref) [[ $loaded == */blas/libblas.so* && $loaded != *openblas* ]] ;;
    openblas) [[ $loaded == *"$OPENBLAS_LIB"/libopenblas* ]] ;;
  esac || { log "error: $2 was run with '$loaded', not the $1 BLAS"; return 1; }
}

bench_stokes() {
  local exe=$build/bench/bench_stokes tmpd blas ord f cfg best
  [ -x "$exe" ] || { log "error: $exe not built"; return 1; }
  tmpd=$(mktemp -d "$build/bench-stokes.XXXXXX")
  tmpdirs+=("$tmpd")
  OPENBLAS_LIB=
  if [[ " $BENCH_BLAS " == *" openblas "* ]]; then
    OPENBLAS_LIB=$(find_openblas) || { log "warning: no OpenBLAS; its runs are skipped"; OPENBLAS_LIB=; }
  fi
  local t0=$SECONDS
  for blas in $BENCH_BLAS; do
    [ "$blas" = openblas ] && [ -z "$OPENBLAS_LIB" ] && continue
    for ord in $BENCH_ORDERINGS; do
      f=$out/stokes_${ord}_${blas}.dat
      log "stokes: ordering $ord, BLAS $blas"
      run_blas "$blas" "$exe" --ordering "$ord" --max-ndof "$BENCH_MAX_NDOF" --out "$f"
      check_blas "$blas" "$f"
    done
  done

  # Summary: the largest size of every configuration; the fastest (total_best_s) becomes stokes.dat.
  {
    echo "# bench_stokes summary at the largest size: $(grep -m1 '^# machine:' "$f" | cut -c3-)"
    echo "# reference BLAS: $(readlink -f "$REF_BLAS_SO"); OpenBLAS: ${OPENBLAS_LIB:-not run}" \
         "(OPENBLAS_NUM_THREADS=$OPENBLAS_THREADS)"
    echo "# libblas.so.3 alternative (unchanged): $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)"
    echo "# wall time of all stokes runs: $((SECONDS - t0)) s"
    echo "# total_s = pattern + assemble + symbolic + numeric + solve (first solve); *_best_s and"
    echo "#   numeric_reuse_s: minimum over the repeated solves (the machine is shared: expect noise)"
    echo "# lu_nnz_est, flops_est: UMFPACK symbolic estimates (independent of the load); fastest: total_best_s"
    echo "# config ordering blas ndof numeric_s numeric_reuse_s total_s total_best_s peak_rss_mb lu_nnz_est flops_est"
    for blas in $BENCH_BLAS; do
      for ord in $BENCH_ORDERINGS; do
        f=$out/stokes_${ord}_${blas}.dat
        [ -e "$f" ] || continue
        awk -v c="${ord}_${blas}" -v o="$ord" -v b="$blas" '!/^#/ { l = $0 }
          END { split(l, a); print c, o, b, a[1], a[4], a[13], a[15], a[16], a[6], a[19], a[20] }' "$f"
      done
    done
  } > "$tmpd/summary"
  best=$(awk '!/^#/ && (t == "" || $8 < t) { t = $8; c = $1 } END { print c }' "$tmpd/summary")
  echo "# fastest: $best" >> "$tmpd/summary"
  publish "$tmpd/summary" "$out/stokes_summary.dat"
  publish "$out/stokes_${best}.dat" "$out/stokes.dat"
  log "stokes: fastest configuration $best -> $out/stokes.dat"
  cat "$out/stokes_summary.dat" >&2

  if command -v gnuplot >/dev/null; then
    gnuplot -e "datafile='$out/stokes.dat'; outfile='$tmpd/stokes.png'; config='${best/_/, BLAS }'" \
      "$here/stokes.gp" && publish "$tmpd/stokes.png" "$out/stokes.png"
  else
    log "warning: gnuplot not found (package gnuplot-nox); reports/bench/stokes.png not made"
  fi
}

# adapt: rebuild + transfer cost against the number of triangles (reports/bench/adapt.dat)
bench_adapt() {
  local exe=$build/bench/bench_adapt tmpd
  tmpd=$(mktemp -d)
  "$exe" --out "$tmpd/adapt.dat" && publish "$tmpd/adapt.dat" "$out/adapt.dat"
  if command -v gnuplot >/dev/null; then
    gnuplot -e "datafile='$out/adapt.dat'; outfile='$tmpd/adapt.png'" "$here/adapt.gp" &&
      publish "$tmpd/adapt.png" "$out/adapt.png"
  fi
  rm -rf "$tmpd"
}

# step: the Fig. 2 time step, today's method against the new one (bench/step.sh)
bench_step() {
  BENCH_OUT=$out bash "$here/step.sh" "$build/pfcell" "${BENCH_STEP:-quick}"
}

t_all=$SECONDS
for b in $BENCHES; do
  "bench_$b"
done
log "all benchmarks ($BENCHES) done in $((SECONDS - t_all)) s"
