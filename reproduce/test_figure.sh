#!/usr/bin/env bash
# The figure driver (reproduce/figure.c) on a synthetic figure, without running the solver:
#   - errors in a description name the file and line (an undefined level, an unknown key, a bad time);
#   - the manifest: the product of the level lists, names joined by '_', overrides in level order,
#     the engine line, extra command-line overrides appended, --dir moving every run;
#   - the summary from hand-made run tables: c_R - c_L = 0.004 exp(0.3 t) gives lambda 0.3 (to 1e-6)
#     and its halves, the direction is the sign of u_cell at the end, an unfinished run stops it
#     (exit 4) unless --partial, which writes the finished rows and says so; all --no-run (or
#     FIGURE_NO_RUN=1) writes that partial summary and starts no run;
#   - directions.dat from the same runs, by case (seeds together): split, binomial probability,
#     undecided runs, polarisation and peak;
#   - Table II from that summary: active, mirror and passive counts and the agreement column.
# usage: test_figure.sh FIGURE SOURCE_DIR WORK_DIR
set -uo pipefail
fig=$1 src=$(cd "$2" && pwd) work=$3
rm -rf "$work/figure_test"
mkdir -p "$work/figure_test" && cd "$work/figure_test" || exit 1
fail() { echo "test_figure: FAIL: $*"; exit 1; }
expect_error() { # FILE WANTED...
  local f=$1 out
  shift
  out=$("$fig" manifest "$f" 2>&1) && fail "$f accepted"
  for w in "$@"; do grep -qF -- "$w" <<< "$out" || fail "$f: message lacks '$w': $out"; done
}
cp "$src/data/scenes/smoke.ini" scene.ini
printf '[figure]\ntitle = T\nscene = scene.ini\ndir = d\n[levels]\na = model.Pe=1\n[runs]\ng = a b\n' > undef.ini
expect_error undef.ini "undef.ini:8:" "level 'b' is not defined"
printf '[figure]\ntitle = T\nscene = scene.ini\ndir = d\ncolour = red\n' > key.ini
expect_error key.ini "key.ini:5:" "no key 'colour'"
printf '[figure]\ntitle = T\nscene = scene.ini\ndir = d\nprofiles = 3 1\n' > times.ini
expect_error times.ini "times.ini:5:" "profiles = 3 1"

cat > fig.ini <<'EOF'
[figure]
title = Synthetic
scene = scene.ini
dir = out
runs = runs
profiles = 1
summary = Pe direction u_cell_end lambda lambda_first lambda_second dc_0 u_cell_mean film_end u_cell_change_2 myosin t_u_turn t_dc_turn t_polarised u_peak t_peak pair_direction t_pair u_pair_end
fit = 1 3
[levels]
cue = model.Pe=2
grad_right = model.friction_right=10
grad_left = model.friction_left=10
passive = model.surface=passive
s1 = init.seed=1
s2 = init.seed=2
[runs]
active = cue | grad_right grad_left | s1 s2
drop = cue | passive | (s1)
EOF
"$fig" manifest fig.ini numerics.t_end=0.5 || fail "manifest"
m=out/manifest.txt
grep -qx 'engine figure --figure fig.ini' $m || fail "engine line: $(grep engine $m)"
[ "$(grep -vc '^#\|^engine' $m)" = 5 ] || fail "5 runs expected: $(cat $m)"
grep -qx 'cue_grad_right_s2 scene.ini out/runs/cue_grad_right_s2 model.Pe=2 model.friction_right=10 init.seed=2 numerics.t_end=0.5' $m ||
  fail "run line: $(grep cue_grad_right_s2 $m)"
grep -qx 'cue_passive scene.ini out/runs/cue_passive model.Pe=2 model.surface=passive init.seed=1 numerics.t_end=0.5' $m ||
  fail "a bracketed level names the run or drops its overrides: $(grep cue_passive $m)"
"$fig" manifest fig.ini --dir elsewhere > /dev/null && grep -q ' elsewhere/runs/cue_passive ' elsewhere/manifest.txt ||
  fail "--dir does not move the runs"

# hand-made runs: finished, to t_end = 0.5 ... here the scene's t_end is overridden to 4
"$fig" manifest fig.ini numerics.t_end=4 > /dev/null || fail "manifest t_end 4"
mkrun() { # NAME U_END SIGN_OF_DC [turn: u = U_END (t - 1) / 3, through zero at t = 1] [amplitude of dc, 0.004]
  local d=out/runs/$1
  mkdir -p "$d"
  echo "finished step=40 t=4" > "$d/run_status.txt"
  awk -v u="$2" -v s="$3" -v turn="${4:-}" -v a="${5:-0.004}" 'BEGIN {
    print "# step t V_rel m_rel u_cell z_left z_right u_left u_right c_left c_right ndof cells axis_cells courant step_seconds"
    for (i = 0; i <= 40; i++) { t = i / 10; dc = s * a * exp(0.3 * t); uc = turn ? u * (t - 1) / 3 : u * t / 4
      printf "%d %.6f 1 1 %.8e -1 1 0 0 %.12e %.12e 100 1 1 0 0.5\n", i, t, uc, 1 - dc / 2, 1 + dc / 2 } }' > "$d/timeseries.dat"
}
mkrun cue_grad_right_s1 0.01 1
mkrun cue_grad_right_s2 0.02 1 '' 0.2  # |c_R - c_L| = 0.2 exp(0.3 t) reaches 0.5 at t = 3.05
mkrun cue_grad_left_s1 -0.01 -1
mkrun cue_grad_left_s2 -0.02 -1
"$fig" summary fig.ini numerics.t_end=4 > /dev/null 2>&1
[ $? = 4 ] || fail "summary with an unfinished run should exit 4"
"$fig" summary fig.ini --partial numerics.t_end=4 > /dev/null || fail "summary --partial"
grep -q '^# partial: 4 of the 5 runs' out/summary.dat || fail "partial header: $(head -3 out/summary.dat)"
# all --no-run (and FIGURE_NO_RUN=1): the summary of the finished runs and the figure, no run
# started (the fifth run, cue_passive, has no directory yet: the runner would start it)
for how in flag env; do
  rm -f out/summary.dat
  if [ $how = flag ]; then "$fig" all fig.ini --no-run --gnuplot true numerics.t_end=4 > /dev/null 2> norun.err
  else FIGURE_NO_RUN=1 "$fig" all fig.ini --gnuplot true numerics.t_end=4 > /dev/null 2> norun.err; fi
  [ $? = 0 ] || fail "all, no run ($how): $(cat norun.err)"
  grep -q 'no run starts' norun.err || fail "all, no run ($how): no notice: $(cat norun.err)"
  grep -q '^# partial: 4 of the 5 runs' out/summary.dat || fail "all, no run ($how): no partial summary"
  [ -e out/runs/cue_passive ] && fail "all, no run ($how): a run was started"
done
# a running run: --partial copies the profile times it has passed (profiles/ holds every 10th
# step; the profile time 1 is step 100 at the default dt 0.01), not those ahead of its last row
d=out/runs/cue_passive
mkdir -p $d/profiles
echo "running step=5 t=0.5" > $d/run_status.txt
printf '# centreline (rho = 0) at t = 1\n# z u_z v_z phi c\n0 0.01 0.01 1 1\n' > $d/profiles/centreline_00000100.dat
awk 'BEGIN { print "# step t V_rel m_rel u_cell z_left z_right u_left u_right c_left c_right ndof cells axis_cells courant step_seconds"
  for (i = 0; i <= 5; i++) printf "%d %.6f 1 1 0 -1 1 0 0 1 1 100 1 1 0 0.5\n", i, i / 10 }' > $d/timeseries.dat
"$fig" summary fig.ini --partial numerics.t_end=4 > /dev/null || fail "summary --partial, one run at t = 0.5"
[ -e $d/centreline_t1.00.dat ] && fail "a profile time the running run has not reached was copied"
awk 'BEGIN { for (i = 6; i <= 15; i++) printf "%d %.6f 1 1 0 -1 1 0 0 1 1 100 1 1 0 0.5\n", i, i / 10 }' >> $d/timeseries.dat
"$fig" summary fig.ini --partial numerics.t_end=4 > /dev/null || fail "summary --partial, one run at t = 1.5"
cmp -s $d/centreline_t1.00.dat $d/profiles/centreline_00000100.dat || fail "the passed profile time of a running run was not copied"
grep -q '^# partial: 4 of the 5 runs' out/summary.dat || fail "a running run counted as finished"
rm -rf $d
mkrun cue_passive 0.0009 -1 turn
printf '# surface\n# cell s z rho\n0 0 -1 0\n0 1 -0.5 0.85\n0 2 0 0.9\n0 3 0.5 0.87\n0 4 1 0\n' > out/runs/cue_grad_right_s1/surface_t4.00.dat
# two cells: cell 0 at -0.1 + 0.05 t (left until t = 2), cell 1 at 0.05; a row with one cell (merged) is not a pair's
awk 'BEGIN { print "# step t cell ncells V V_rel u_cell"; n = split("0 0.5 1 1.5 2.5 3 4", T, " ")
  for (i = 1; i <= n; i++) { t = T[i]; printf "%d %g 0 2 1 1 %.6f\n%d %g 1 2 1 1 0.05\n", 10 * t, t, -0.1 + 0.05 * t, 10 * t, t
    if (t == 3) printf "35 3.5 0 1 2 2 -0.3\n" } }' > out/runs/cue_grad_right_s1/cells.dat
"$fig" summary fig.ini numerics.t_end=4 > /dev/null || fail "summary"
s=out/summary.dat
grep -q '^# case Pe direction u_cell_end lambda lambda_first lambda_second dc_0 u_cell_mean film_end u_cell_change_2 myosin t_u_turn t_dc_turn t_polarised u_peak t_peak pair_direction t_pair u_pair_end (' $s || fail "header: $(grep '# case' $s)"
awk '$1 == "cue_grad_right_s1" { if ($2 != 2 || $3 != "right") exit 1
       for (k = 5; k <= 7; k++) if ($k - 0.3 > 1e-6 || 0.3 - $k > 1e-6) exit 1
       if (($9 - 0.005)^2 > 1e-16 || ($10 - 0.1)^2 > 1e-16) exit 1
       if (($11 - 0.5)^2 > 1e-12 || $12 != "front" || $13 != 0 || $14 != 0) exit 1; exit 0 }
     END { }' $s || fail "lambda, direction, mean speed or film of cue_grad_right_s1: $(grep cue_grad_right_s1 $s)"
awk '$1 == "cue_grad_right_s1" { exit !($15 == "nan" && ($16 - 0.01)^2 < 1e-16 && $17 == 4 &&
       $18 == "same_right" && $19 == 1.5 && ($20 - 0.075)^2 < 1e-14) }' $s ||
  fail "t_polarised (never), peak, or the pair of cue_grad_right_s1: $(grep cue_grad_right_s1 $s)"
awk '$1 == "cue_grad_right_s2" { exit !($15 == 3.1 && ($16 - 0.02)^2 < 1e-16 && $17 == 4 && $18 == "none" && $19 == "nan") }' $s ||
  fail "t_polarised, peak, or no cells.dat of cue_grad_right_s2: $(grep cue_grad_right_s2 $s)"
awk '$1 == "cue_passive" { exit !(($16 - 0.0009)^2 < 1e-16 && $17 == 4) }' $s || fail "peak of cue_passive: $(grep cue_passive $s)"
awk '$1 == "cue_grad_left_s1" { exit !($10 == "nan" && ($9 + 0.005)^2 < 1e-16) }' $s ||
  fail "mean speed, or film without a profile, of cue_grad_left_s1: $(grep cue_grad_left_s1 $s)"
awk '$1 == "cue_passive" { exit !($12 == "rear" && ($13 - 1.1)^2 < 1e-12 && $14 == 0 && ($11 - 2 / 3)^2 < 1e-6) }' $s ||
  fail "myosin side, turn times or change of cue_passive (u through zero at t = 1): $(grep cue_passive $s)"
grep -q '^cue_grad_left_s1 2 left ' $s || fail "direction of cue_grad_left_s1"
[ -e out/runs/cue_passive/surface_t1.00.dat ] && fail "a profile copied from a run that has none"
# directions.dat: the seeds of a case together (the name without its seed), the split, the
# binomial probability, the speeds at t = 10 and 20 (nan: these runs end at 4), polarisation, peak
d=out/directions.dat
grep -qx 'cue_grad_right 2 0 2 0 0.5 nan nan nan nan 1 3.1 nan 1.5000e-02 4' $d || fail "case row: $(grep cue_grad_right $d)"
grep -qx 'cue_grad_left 2 2 0 0 0.5 nan nan nan nan 0 nan nan 1.5000e-02 4' $d || fail "case row: $(grep cue_grad_left $d)"
grep -qx 'cue_passive 1 0 0 1 1 nan nan nan nan 0 nan nan 9.0000e-04 4' $d || fail "undecided row: $(grep cue_passive $d)"

# the cue's row as the paper's frictiotaxis row, under the section name $1
t2_row() {
  printf '[%s]\npaper = towards high friction\npaper_passive = no\nfigure = fig.ini\n' "$1"
  printf 'active = cue_grad_right\nmirror = cue_grad_left\npassive = cue_passive\n'
}
{
  printf '[table2]\npassive_min_speed = 1e-3\n'
  t2_row frictiotaxis
  t2_row suffixed
  printf 'suffix = _s2\n'
  t2_row passive_suffixed
  printf 'suffix = _s2\npassive_suffix = _passive\n'
  printf '[missing]\npaper = somewhere\npaper_passive = yes\nfigure = nofig.ini\nactive = a\nmirror = b\npassive = c\n'
  # cue and mirror swapped: every run decided, each the other way (0/2 and 0/2, none undecided)
  printf '[swapped]\npaper = towards high friction\npaper_passive = no\nfigure = fig.ini\n'
  printf 'active = cue_grad_left\nmirror = cue_grad_right\npassive = cue_passive\n'
  # the passive droplet (9e-4 at its end) as the active run: below active_min_speed, undecided
  printf '[slow]\npaper = towards high friction\npaper_passive = no\nfigure = fig.ini\n'
  printf 'active = cue_passive\nmirror = cue_grad_left\npassive = cue_passive\n'
} > t2.ini
"$fig" table2 t2.ini --out . || fail "table2"
grep -qx 'frictiotaxis towards_high_friction no 2/2 2/2 0/1 no yes 0' table2.dat || fail "row: $(grep frictiotaxis table2.dat)"
grep -qx 'suffixed towards_high_friction no 1/1 1/1 - - partial 0' table2.dat || fail "suffix row: $(grep suffixed table2.dat)"
grep -qx 'passive_suffixed towards_high_friction no 1/1 1/1 0/1 no yes 0' table2.dat ||
  fail "passive_suffix row: $(grep passive_suffixed table2.dat)"
grep -qx 'missing somewhere yes - - - - not_run -' table2.dat || fail "missing row: $(grep missing table2.dat)"
grep -q '^| frictiotaxis | towards high friction | no | 2/2 | 2/2 | 0/1 | yes | 0 |$' table2.md || fail "markdown: $(cat table2.md)"
grep -qx 'swapped towards_high_friction no 0/2 0/2 0/1 no no 0' table2.dat || fail "swapped row: $(grep swapped table2.dat)"
grep -qx 'slow towards_high_friction no 0/1 2/2 0/1 no no 1' table2.dat || fail "slow row: $(grep slow table2.dat)"
# the active runs' speed rule: above every run's |u_cell_end| (at most 0.02 here) all four are
# undecided, none counts for a direction, and the row does not agree
# the passive column keeps its own rule: passive_min_speed 5e-4 lets the droplet (9e-4) follow
sed 's/^passive_min_speed = 1e-3$/passive_min_speed = 5e-4\nactive_min_speed = 0.5/' t2.ini > t2slow.ini
mkdir -p slow && "$fig" table2 t2slow.ini --out slow || fail "table2 with active_min_speed"
grep -qx 'frictiotaxis towards_high_friction no 0/2 0/2 1/1 yes no 4' slow/table2.dat ||
  fail "undecided row: $(grep frictiotaxis slow/table2.dat)"
# rung_check.sh: a run against a partner at fixed times (the partner ends at t = 2: nan after)
rc=$(dirname "$0")/rung_check.sh
mkdir -p rc_ref rc_a
for d in rc_ref:1 rc_a:1.1; do
  awk -v f="${d#*:}" -v n="$([ "${d%%:*}" = rc_a ] && echo 2 || echo 4)" 'BEGIN {
    print "# step t V_rel m_rel u_cell z_left z_right u_left u_right c_left c_right ndof cells axis_cells courant step_seconds"
    for (i = 0; i <= 10 * n; i++) printf "%d %.6f 1 1 %.8e -1 1 0 0 1 %.8e 100 1 1 0 0.5\n", i, i / 10, f * 0.01 * i, 1 + 0.001 * i }' > "${d%%:*}/timeseries.dat"
done
bash "$rc" rc.dat 1,2,3,9 rc_ref rc_a || fail "rung_check"
[ "$(grep -vc '^#' rc.dat)" = 3 ] || fail "rung_check: rows at the reference's times only: $(cat rc.dat)"
awk '$1 == 2 { ok = ($2 - 0.2)^2 < 1e-14 && ($3 - 0.02)^2 < 1e-14 && ($6 - 0.1)^2 < 1e-8 && $7^2 < 1e-14 } END { exit !ok }' rc.dat ||
  fail "rung_check at t = 2: $(grep '^2 ' rc.dat)"
grep -q '^3 0.3 0.03 nan nan nan nan$' rc.dat || fail "rung_check past the partner's end: $(grep '^3 ' rc.dat)"
# a partner not run yet (no directory): nan columns, named so; one with a directory but no table,
# or a reference without a table: refused
bash "$rc" rc.dat 1,2 rc_ref rc_a missing 2> /dev/null || fail "rung_check refused a partner not run yet"
grep -q '^# run 2: missing (not run yet)$' rc.dat || fail "rung_check: the partner not run yet is not named so"
grep -q '^2 .* nan nan nan nan$' rc.dat || fail "rung_check: the partner not run yet has values: $(grep '^2 ' rc.dat)"
mkdir -p notable
bash "$rc" rc.dat 1 rc_ref notable 2> /dev/null && fail "rung_check accepted a run without a table"
bash "$rc" rc.dat 1 missing rc_a 2> /dev/null && fail "rung_check accepted a reference not run"
[ -z "$(ls rc.dat.* 2> /dev/null)" ] || fail "rung_check left temporary files: $(ls rc.dat.*)"
# --cell K: one cell of a pair from cells.dat (cell 1 with u = 3 f 0.01 t, c_R - c_L = -f 0.002 t;
# cell 0 with other values, which must not be picked)
for d in rc_ref:1 rc_a:1.1; do
  awk -v f="${d#*:}" 'BEGIN {
    print "# step t cell ncells V V_rel u_cell z_left z_right u_left u_right c_left c_right axis"
    for (i = 0; i <= 40; i++) for (k = 0; k < 2; k++)
      printf "%d %.6f %d 2 1 1 %.8e -1 1 0 0 %.8e 1 1\n", i, i / 10, k, (k ? 3 : -7) * f * 0.01 * i, 1 + (k ? f : 5) * 0.002 * i }' > "${d%%:*}/cells.dat"
done
bash "$rc" --cell 1 rc.dat 1,2 rc_ref rc_a || fail "rung_check --cell"
awk '$1 == 2 { ok = ($2 - 0.6)^2 < 1e-14 && ($3 + 0.04)^2 < 1e-14 && ($6 - 0.1)^2 < 1e-8 && ($7 + 0.004)^2 < 1e-12 } END { exit !ok }' rc.dat ||
  fail "rung_check --cell 1 at t = 2: $(grep '^2 ' rc.dat)"
bash "$rc" --cell one rc.dat 1 rc_ref rc_a 2> /dev/null && fail "rung_check accepted --cell one"
# wall_s: the sum of timing.dat's total column over its segments; without timing.dat, the row's
# step seconds times the steps since the last row (0.5 s x 40 steps)
printf '[figure]\ntitle = W\nscene = scene.ini\ndir = wout\nruns = runs\nsummary = wall_s\n[levels]\ncue = model.Pe=2\ns1 = init.seed=1\n[runs]\nw = cue | s1\n' > wfig.ini
mkdir -p wout/runs/cue_s1
cp out/runs/cue_grad_right_s1/timeseries.dat out/runs/cue_grad_right_s1/run_status.txt wout/runs/cue_s1/
"$fig" summary wfig.ini numerics.t_end=4 > /dev/null 2>&1 || fail "wall_s summary"
[ "$(awk '$1 == "cue_s1" {print $NF}' wout/summary.dat)" = 20 ] || fail "wall_s from the table rows: $(grep '^cue_s1' wout/summary.dat)"
{ echo "# where the time goes"; echo "# step_from step_to steps mean_ndof ch stokes_assemble stokes_factor stokes_solve extension concentration adapt output total factorisations krylov_its"
  echo "0 25 25 100 1 1 1 1 1 1 0.5 0.5 7.25 3 0"; echo "25 40 15 100 0.5 0.5 0.5 0.5 0.5 0.5 0.25 0.25 3.5 2 0"; } > wout/runs/cue_s1/timing.dat
"$fig" summary wfig.ini numerics.t_end=4 > /dev/null 2>&1 || fail "wall_s summary with timing.dat"
[ "$(awk '$1 == "cue_s1" {print $NF}' wout/summary.dat)" = 11 ] || fail "wall_s from timing.dat (7.25 + 3.5): $(grep '^cue_s1' wout/summary.dat)"
echo "test_figure: descriptions, manifest, summary, partial summary and Table II: 1 passed, 0 failed"
