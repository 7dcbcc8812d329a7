#!/usr/bin/env bash
# Marangoni mobility of the cell's side against the wall film (make verify-full; notes/2026-12-fig2-study.md, session 6).
#   usage: film_mobility.sh PFCELL SOURCE_DIR OUT_DIR [WORK_DIR]
#          film_mobility.sh --check SOURCE_DIR DIR   (only the checks, on DIR/film_mobility.dat)
# (the pfcell runs go to WORK_DIR, default OUT_DIR/film_mobility_runs; runs already there are reused)
# The Fig. 2 cigar (length 3.24) with its height set so that the wall film is d, c = 1 + A P_1(cos theta)
# (A = 0.02) and c = 1 (A = 0), one step of fig2.ini (Pe 25, dt 0.01) at eps 0.04, 0.02, 0.01 with
# h_int = eps/2.  On the cylindrical side (|z| < 0.3) the Marangoni stress Pe sigma'(1) dc/dz drives
# the cortex along the wall; the mobility is
#   M = (u_z(A) - u_z(0)) / (Pe sigma'(1) dc/dz),   sigma'(1) = 1,
# side means of the phi = 1/2 contour (the A = 0 run removes the capillary rounding flow).  The film
# shear alone would give M = d (Couette); the interior adds resistance, so M < d.  The growth rate of
# the 1-mode in Fig. 2 is about Pe M - D (D the surface diffusion of the mode), so M sets how the
# film, and through it eps, changes the growth.
# Asserted: the A = 0 side flow is below 1e-3 of the Marangoni response; M grows with d at every eps;
# 0 < M < d; at every d >= 0.08 the change from eps 0.02 to 0.01 is smaller than from 0.04 to 0.02;
# at eps 0.02, d 0.08 the finer meshes h_int 0.0069 and 0.005 change M by less than 1e-3; the table
# holds one complete row for every eps and d and every finer mesh (a missing or failed run fails:
# the checks above skip nothing), so a partial run (MOBILITY_EPS ...) fails by design.
# Writes OUT_DIR/film_mobility.dat (eps d h_int rho_side dcdz u_A u_0 M) and film_mobility.png.
set -euo pipefail
usage="usage: film_mobility.sh PFCELL SOURCE_DIR OUT_DIR [WORK_DIR] | --check SOURCE_DIR DIR"
PFCELL=${1:?$usage}
SRC=${2:?$usage}
. "$SRC/scripts/old_step.sh"
OUT=${3:?$usage}
GNUPLOT=${GNUPLOT:-gnuplot}
EPS=${MOBILITY_EPS:-"0.04 0.02 0.01"}
FILMS=${MOBILITY_FILMS:-"0.04 0.06 0.08 0.12 0.16"}
MESH=${MOBILITY_MESH:-"0.0069 0.005"}
A=0.02
work=${4:-$OUT/film_mobility_runs}

# side means on |z| < 0.3 of a surface profile: rho, dc/dz (least squares), u_z
side() {
  awk '!/^#/ && NF >= 9 && $3 > -0.3 && $3 < 0.3 {n++; sz += $3; sc += $5; szz += $3 * $3; szc += $3 * $5; su += $6; r += $4}
    END {if (n < 5) exit 1; printf "%.6f %.8e %.8e\n", r / n, (n * szc - sz * sc) / (n * szz - sz * sz), su / n}' "$1"
}

rows=()
# one row: mobility at eps, film d, mesh h
mobility() {
  local eps=$1 d=$2 h=$3 height amp dir tag
  height=$(awk -v d="$d" 'BEGIN {print 2 * (1 - d)}')
  tag="eps${eps}_d${d}"
  [ "$h" = "$(awk -v e="$eps" 'BEGIN {print e / 2}')" ] || tag="${tag}_h$h"
  for amp in $A 0; do
    dir="$work/${tag}_A$amp"
    [ -f "$dir/profiles/surface_00000001.dat" ] && continue
    # one plain step (no sub-stepped start) on the mesh the committed table was made with
    "$PFCELL" run "$SRC/data/scenes/fig2.ini" "model.eps=$eps" "numerics.h_int=$h" "cell.height=$height" \
      init.concentration=mode "init.amplitude=$amp" numerics.dt=0.01 numerics.t_end=0.01 output.table_interval=0.01 \
      output.field_interval=1 output.checkpoint_interval=1 "${OLD_STEP[@]}" --out "$dir" --quiet
  done
  local sa s0
  sa=$(side "$work/${tag}_A$A/profiles/surface_00000001.dat") || { echo "FAIL $tag: no side points (A = $A)"; exit 1; }
  s0=$(side "$work/${tag}_A0/profiles/surface_00000001.dat") || { echo "FAIL $tag: no side points (A = 0)"; exit 1; }
  read -r rho g ua <<< "$sa"
  read -r _ _ u0 <<< "$s0"
  rows+=("$(awk -v e="$eps" -v d="$d" -v h="$h" -v r="$rho" -v g="$g" -v ua="$ua" -v u0="$u0" \
    'BEGIN {printf "%s %s %s %.5f %.6e %.6e %.6e %.6e\n", e, d, h, r, g, ua, u0, (ua - u0) / (25 * g)}')")
}
if [ "$PFCELL" != --check ]; then
  mkdir -p "$work"
  for eps in $EPS; do
    for d in $FILMS; do mobility "$eps" "$d" "$(awk -v e="$eps" 'BEGIN {print e / 2}')"; done
  done
  # the mesh: eps 0.02, d 0.08 at h_int 0.0069 and 0.005 besides eps/2
  for h in $MESH; do mobility 0.02 0.08 "$h"; done

  tmp="$OUT/film_mobility.dat.tmp"
  {
    echo "# Marangoni mobility of the side against the wall film d (verify/film_mobility.sh): one step of fig2.ini"
    echo "# with c = 1 + $A P_1 and c = 1, cigar height 2 (1 - d); M = (u_A - u_0) / (Pe dc/dz) on |z| < 0.3"
    echo "# eps d h_int rho_side dcdz u_A u_0 M"
    printf '%s\n' "${rows[@]}"
  } > "$tmp"
  mv "$tmp" "$OUT/film_mobility.dat"
fi

check() { if ! awk "$1" "$OUT/film_mobility.dat"; then fail=1; fi; }
fail=0
[ -f "$OUT/film_mobility.dat" ] || { echo "FAIL: no $OUT/film_mobility.dat"; exit 1; }
# complete: one row of 8 numbers for each eps and d at h_int = eps/2 and for each finer mesh
neps=$(wc -w <<< "$EPS") nfilm=$(wc -w <<< "$FILMS") nmesh=$(wc -w <<< "$MESH")
check "!/^#/ && NF > 0 {n++; if (NF != 8) {printf \"FAIL line %d: %d fields, expected 8\\n\", NR, NF; bad = 1}
    for (i = 1; i <= NF; i++) if (\$i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?\$/) {printf \"FAIL line %d: field %d is '%s'\\n\", NR, i, \$i; bad = 1}}
  END {if (n != $neps * $nfilm + $nmesh) {printf \"FAIL: %d rows, expected %d (%d eps x %d films + %d meshes)\\n\", n, $neps * $nfilm + $nmesh, $neps, $nfilm, $nmesh; bad = 1}
    else printf \"ok   %d rows (%d eps x %d films + %d meshes)\\n\", n, $neps, $nfilm, $nmesh; exit bad}"
# the uniform run has no side flow to speak of; 0 < M < d
check '!/^#/ { if (!($7 < 1e-3 * ($6 - $7) && $7 > -1e-3 * ($6 - $7))) {printf "FAIL eps %s d %s: side flow %.3e at c = 1 against the response %.3e\n", $1, $2, $7, $6 - $7; bad = 1}
  else if (!($8 > 0 && $8 < $2)) {printf "FAIL eps %s d %s: M = %.4f not in (0, d)\n", $1, $2, $8; bad = 1}
  else printf "ok   eps %s d %s h_int %s: M = %.4f in (0, d), side flow at c = 1 %.1e of the response\n", $1, $2, $3, $8, $7 / ($6 - $7)}
  END {exit bad}'
# M grows with the film at every eps (rows at h_int = eps/2, ordered by d within an eps)
check '!/^#/ && $3 == $1 / 2 { if ($1 == pe && !($8 > pm)) {printf "FAIL eps %s: M %.4f at d %s is not above %.4f at d %s\n", $1, $8, $2, pm, pd; bad = 1}
  pe = $1; pm = $8; pd = $2 } END {if (!bad) print "ok   M grows with d at every eps"; exit bad}'
# at every d >= 0.08 (two eps of the coarsest): |M(0.01) - M(0.02)| < |M(0.02) - M(0.04)| (the
# diffuse-interface error shrinks with eps).  At d = 0.04 the eps 0.04 profile is cut at one eps
# from its centre and M is not monotone in eps; that row is reported, not asserted.
check '!/^#/ && $3 == $1 / 2 {m[$1 " " $2] = $8; if ($2 >= 0.08) ds[$2] = 1}
  END {for (d in ds) { a = m["0.04 " d]; b = m["0.02 " d]; c = m["0.01 " d];
      if (a == "" || b == "" || c == "") {printf "FAIL d %s: a row at eps 0.04, 0.02 or 0.01 is missing\n", d; bad = 1; continue}
      d1 = b - a; d2 = c - b; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2;
      if (!(d2 < d1)) {printf "FAIL d %s: |M(0.01) - M(0.02)| = %.4f not below |M(0.02) - M(0.04)| = %.4f\n", d, d2, d1; bad = 1}
      else printf "ok   d %s: M 0.04 -> 0.02 -> 0.01: %.4f %.4f %.4f (changes %.4f, %.4f; ratio %.2f)\n", d, a, b, c, d1, d2, d1 / d2 }
    exit bad}'
# the mesh: M at eps 0.02, d 0.08 within 1e-3 of its value at h_int = eps/2 for the finer meshes
check '!/^#/ && $1 == 0.02 && $2 == 0.08 {if ($3 == 0.01) m0 = $8; else {h[$3] = $8; nh++}}
  END {if (m0 == "" || nh == 0) {printf "FAIL eps 0.02 d 0.08: the row at h_int 0.01 or the finer meshes missing\n"; exit 1}
    for (k in h) {r = h[k] / m0 - 1; if (r < 0) r = -r;
      if (!(r < 1e-3)) {printf "FAIL eps 0.02 d 0.08: M %.6f at h_int %s differs by %.2e from %.6f at 0.01\n", h[k], k, r, m0; bad = 1}
      else printf "ok   eps 0.02 d 0.08: M %.6f at h_int %s, %.6f at 0.01 (relative change %.1e)\n", h[k], k, m0, r}
    exit bad}'
if [ "$PFCELL" != --check ] && command -v "$GNUPLOT" > /dev/null; then "$GNUPLOT" -e "dir='$OUT'" "$SRC/verify/film_mobility.gp"; fi
[ "$fail" = 0 ] && echo "film_mobility: all checks passed" || { echo "film_mobility: FAILED"; exit 1; }
