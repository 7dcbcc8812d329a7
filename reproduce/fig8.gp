# Fig. 8: gnuplot -e "dir='reports/fig8'" reproduce/fig8.gp  (runs: reproduce/figures/fig8.ini;
# threshold.dat: reproduce/pe_threshold.c).  Per channel and rung that has runs: (a) the centred
# concentration c - <c> along the surface against z - z_mid at t = 10 (<c> the mean over the
# contour's points, z_mid the middle of its z range), (b) c_R - c_L against t,
# linear and logarithmic; then lambda against Pe for every channel and rung.
if (!exists("dir")) dir = 'reports/fig8'
pes = "pe0 pe5 pe10 pe15 pe17p5 pe20 pe22p5 pe25 pe27p5 pe30"
pev = "0 5 10 15 17.5 20 22.5 25 27.5 30"
groups = "plain_e04 plain_e03 plain_e02 plain_e04h plain_e03h plain_e02h friction_e04 friction_e03 friction_e02 friction_e02h viscosity_e04 viscosity_e03 viscosity_e02 viscosity_e02h"
set terminal pngcairo size 1500,460 font ",11"
set grid lc rgb "#dddddd"
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
colours = "#2b3a8c #1f78b4 #33a0c8 #2a9d3a #9acd32 #e6ab02 #f07c12 #d7301f #b3006b #7a0177"
col(k) = word(colours, k)
# a run repeated at half the step (level dt005 of fig8.ini, where dt 0.01 was unstable) stands in
# for the one at dt 0.01
rundir(G, k) = have(dir.'/runs/'.G.'_'.word(pes, k).'_dt005/timeseries.dat') ? \
  dir.'/runs/'.G.'_'.word(pes, k).'_dt005' : dir.'/runs/'.G.'_'.word(pes, k)
do for [g = 1:words(groups)] {
  G = word(groups, g)
  nrun = 0
  do for [k = 1:words(pes)] { nrun = nrun + have(rundir(G, k).'/timeseries.dat') }
  if (nrun > 0) {
    set output dir.'/fig8_'.G.'.png'
    set multiplot layout 1,3 title sprintf("Fig. 8, %s: 1-mode start c = 1 + 0.002 cos(theta), no noise", G) noenhanced
    set title "(a) c - <c> along the surface at t = 10"
    set xlabel "z - z_{mid}"
    set ylabel "c - <c>"
    set key top left font ",9"
    array zmid[words(pes)]
    array cmean[words(pes)]
    do for [k = 1:words(pes)] {
      f = rundir(G, k).'/surface_t10.00.dat'
      zmid[k] = NaN
      if (have(f)) {
        stats f u 3:5 nooutput
        zmid[k] = 0.5 * (STATS_min_x + STATS_max_x)
        cmean[k] = STATS_mean_y
      }
    }
    nprof = 0
    do for [k = 1:words(pes)] { if (zmid[k] == zmid[k]) { nprof = nprof + 1 } }
    if (nprof == 0) {
      set xrange [-2:2]
      plot 0 w l lc rgb "#bbbbbb" title "no profile at t = 10 yet"
      unset xrange
    } else {
      plot for [k = 1:words(pes)] (zmid[k] == zmid[k] ? rundir(G, k).'/surface_t10.00.dat' : '/dev/null') \
        u ($3 - zmid[k]):($5 - cmean[k]) w l lw 2 lc rgb col(k) title 'Pe '.word(pev, k)
    }
    set title "(b) c_R - c_L"
    set xlabel "t"
    set ylabel "c_R - c_L"
    set key top left
    plot for [k = 1:words(pes)] (f = rundir(G, k).'/timeseries.dat', have(f) ? f : '/dev/null') \
      u 2:($11 - $10) w l lw 2 lc rgb col(k) title 'Pe '.word(pev, k)
    set title "(b) c_R - c_L, logarithmic"
    set logscale y
    set format y "10^{%L}"
    plot for [k = 1:words(pes)] (f = rundir(G, k).'/timeseries.dat', have(f) ? f : '/dev/null') \
      u 2:(abs($11 - $10)) w l lw 2 lc rgb col(k) title 'Pe '.word(pev, k)
    unset logscale y
    set format y "% g"
    unset multiplot
  }
}

# the growth rate over the fit window against Pe, every channel and rung
set terminal pngcairo size 900,560 font ",11"
set output dir.'/fig8_lambda.png'
set xlabel "Pe"
set ylabel "lambda"
set key top left
set key noenhanced
set title "Growth rate of c_R - c_L (fit window in summary.dat; open: the window's first half, where c_R - c_L\nchanges sign in the second) against Pe" noenhanced
# colour: the rung (e04, e03, e02; e04h, e03h, e02h on h_int = eps/2); dash: the channel (plain solid, friction dashed, viscosity dotted)
rungs = "e04 e03 e02 e04h e03h e02h"
rung_of(G) = (p = strstrt(G, '_'), G[p + 1:])
rc(G) = sum [r = 1:words(rungs)] (word(rungs, r) eq rung_of(G) ? r : 0)
chdash(G) = strstrt(G, 'friction') ? 2 : strstrt(G, 'viscosity') ? 3 : 1
plot for [g = 1:words(groups)] '< grep "^'.word(groups, g).'_" '.dir.'/summary.dat | sort -k2,2g' \
       u 2:(valid(8) ? $8 : $10) w l lw 2 lc rc(word(groups, g)) dt chdash(word(groups, g)) title word(groups, g), \
     for [g = 1:words(groups)] '< grep "^'.word(groups, g).'_" '.dir.'/summary.dat | sort -k2,2g' \
       u 2:(valid(8) ? $8 : 1/0) w p pt 7 lc rc(word(groups, g)) notitle, \
     for [g = 1:words(groups)] '< grep "^'.word(groups, g).'_" '.dir.'/summary.dat | sort -k2,2g' \
       u 2:(valid(8) ? 1/0 : $10) w p pt 6 ps 1.5 lc rc(word(groups, g)) notitle, \
     0 w l lc rgb "black" notitle
