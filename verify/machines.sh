#!/usr/bin/env bash
# make verify-machines: the verification studies (ctest labels fast and verify) under the
# configurations a user's machine may differ in, each against the committed references, and every
# configuration's tables against the first one's within the same tolerances
# (reports/verify/tolerances.ini), so that no entry's tolerance is narrower than what a change of
# thread count, BLAS build or processor kernel moves it by (issue 36, docs/decisions.md 25):
#   omp2       OpenBLAS (the system BLAS), two OpenMP threads (make verify as it runs by default)
#   omp1       OpenBLAS, OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 (the ensemble runner's setting)
#   refblas    the reference BLAS and LAPACK (Debian's libblas3, liblapack3) through
#              LD_LIBRARY_PATH, two threads
#   prescott   OpenBLAS with OPENBLAS_CORETYPE=Prescott: the SSE3 kernels of an older processor
#              in place of this machine's AVX2 ones (another processor's round-off)
# Writes OUT/CONFIG/ (the tables), OUT/CONFIG.ctest.txt, OUT/margins.dat (per table and column,
# the largest difference between configurations and its share of the tolerance) and a summary on
# stdout.  Exit status 1 if a configuration fails a check or differs beyond a tolerance.
# MACHINES_LABELS (default 'fast|verify') picks the ctest labels.
# usage: machines.sh BUILD_DIR SOURCE_DIR OUT [CONFIG ...]
set -uo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) out=$3
shift 3
mkdir -p "$out" && out=$(cd "$out" && pwd)
configs=("$@")
[ ${#configs[@]} -gt 0 ] || configs=(omp2 omp1 refblas prescott)
libdir=/usr/lib/x86_64-linux-gnu
tol=$src/reports/verify/tolerances.ini
refcmp=$build/verify/refcmp
labels=${MACHINES_LABELS:-fast|verify}
rc=0
for c in "${configs[@]}"; do
  envs=()
  case $c in
    omp2) envs=(OMP_NUM_THREADS=2) ;;
    omp1) envs=(OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1) ;;
    refblas)
      if [ ! -e $libdir/blas/libblas.so.3 ] || [ ! -e $libdir/lapack/liblapack.so.3 ]; then
        echo "machines: refblas needs libblas3 and liblapack3 (apt-get install libblas3 liblapack3)" >&2
        rc=1
        continue
      fi
      envs=(OMP_NUM_THREADS=2 LD_LIBRARY_PATH=$libdir/blas:$libdir/lapack) ;;
    prescott) envs=(OMP_NUM_THREADS=2 OPENBLAS_CORETYPE=Prescott) ;;
    *) echo "machines: unknown configuration $c" >&2; exit 2 ;;
  esac
  echo "machines: $c (${envs[*]}): ctest -L '$labels' -j 2" >&2
  t0=$(date +%s)
  (cd "$build" && env "${envs[@]}" ctest -L "$labels" -j 2 --timeout 3000 > "$out/$c.ctest.txt" 2>&1)
  st=$?
  rm -rf "${out:?}/$c" && mkdir -p "$out/$c/fast"
  cp "$build"/verify-tables/*.dat "$out/$c/" 2>/dev/null
  cp "$build"/verify-fast/*.dat "$out/$c/fast/" 2>/dev/null
  echo "machines: $c: $(grep -E 'tests passed|tests failed' "$out/$c.ctest.txt" | tail -1), $(($(date +%s) - t0)) s" >&2
  [ $st = 0 ] || { rc=1; grep -E 'refcmp: .*(difference|FAIL)' "$out/$c.ctest.txt" | sed "s/^/machines: $c: /" >&2; }
done
# every configuration against the first, table by table (those with a committed reference)
base=${configs[0]}
: > "$out/margins.txt"
for c in "${configs[@]:1}"; do
  for tier in . fast; do
    ref=$src/reports/verify/$tier
    tables=()
    for f in "$out/$base/$tier"/*.dat; do
      t=$(basename "$f")
      [ -e "$ref/$t" ] && [ -e "$out/$c/$tier/$t" ] && tables+=("$t")
    done
    [ ${#tables[@]} -gt 0 ] || continue
    REFCMP_MARGIN=1 "$refcmp" "$tol" "$out/$base/$tier" "$out/$c/$tier" "${tables[@]}" > "$out/$c.$tier.cmp.txt"
    [ $? = 0 ] || { rc=1; grep -E 'difference|FAIL' "$out/$c.$tier.cmp.txt" | sed "s/^/machines: $c against $base: /" >&2; }
    sed -n "s|^margin |$c ${tier/./verify} |p" "$out/$c.$tier.cmp.txt" >> "$out/margins.txt"
  done
done
{
  echo "# verify/machines.sh: per configuration, tier, table and column, the largest difference from"
  echo "# configuration $base over the rows and the largest share of its tolerance (1 = at the tolerance)"
  echo "# config tier table column max_diff row max_share"
  sort -k7,7gr "$out/margins.txt"
} > "$out/margins.dat"
echo "machines: largest shares of a tolerance (of $(grep -vc '^#' "$out/margins.dat") columns):" >&2
grep -v '^#' "$out/margins.dat" | head -12 >&2
exit $rc
