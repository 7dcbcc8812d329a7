# Fig. 7: gnuplot -e "dir='reports/fig7'" reproduce/fig7.gp  (runs: reproduce/figures/fig7.ini;
# eps_fit.dat: reproduce/eps_fit.c).  (a) the phi = 1/2 contours at t = 10 for every eps (open
# ends), centred on the middle of their z range, with the wall; (b) u_cell against t, open ends
# solid, closed dashed; (c) the film between cell and wall at t = 10 against eps, with the fitted
# power law of each channel.
if (!exists("dir")) dir = 'reports/fig7'
rungs = "e04 e02 e01"
epsv = "0.04 0.02 0.01"
colours = "#2b3a8c #2a9d3a #d7301f"
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
# the middle of each contour's z range (before any range is set: stats obeys them)
array zmid[3]
do for [k = 1:3] {
  f = dir.'/runs/open_'.word(rungs, k).'/surface_t10.00.dat'
  zmid[k] = NaN
  if (have(f)) { stats f u 3 nooutput; zmid[k] = 0.5 * (STATS_min + STATS_max) }
}
set terminal pngcairo size 1500,460 font ",11"
set output dir.'/fig7.png'
set grid lc rgb "#dddddd"
set multiplot layout 1,3 title "Fig. 7: interface width, polarised start c = 1 + 0.5 cos(theta), Pe 25" noenhanced
set title "(a) phi = 1/2 at t = 10, open ends"
set xlabel "z - z_{mid}"
set ylabel "rho"
set key top right font ",9"
set xrange [-2.5:2.5]
set yrange [-1.1:1.1]
plot for [k = 1:3] (zmid[k] == zmid[k] ? dir.'/runs/open_'.word(rungs, k).'/surface_t10.00.dat' : '/dev/null') \
       u ($3 - zmid[k]):4 w l lw 2 lc rgb word(colours, k) title 'eps '.word(epsv, k), \
     for [k = 1:3] (zmid[k] == zmid[k] ? dir.'/runs/open_'.word(rungs, k).'/surface_t10.00.dat' : '/dev/null') \
       u ($3 - zmid[k]):(-$4) w l lw 2 lc rgb word(colours, k) notitle, \
     1 w l lc rgb "black" notitle, -1 w l lc rgb "black" notitle
unset yrange
set title "(b) u_{cell}"
set xlabel "t"
set ylabel "u_{cell}"
set xrange [0:10]
set key bottom right
plot for [k = 1:3] (f = dir.'/runs/open_'.word(rungs, k).'/timeseries.dat', have(f) ? f : '/dev/null') \
       u 2:5 w l lw 2 lc rgb word(colours, k) title 'open, eps '.word(epsv, k), \
     for [k = 1:3] (f = dir.'/runs/closed_'.word(rungs, k).'/timeseries.dat', have(f) ? f : '/dev/null') \
       u 2:5 w l lw 2 dt 2 lc rgb word(colours, k) title 'closed, eps '.word(epsv, k), \
     0 w l lc rgb "black" notitle
set title "(c) film at t = 10 (smallest wall gap)"
set xlabel "eps"
set ylabel "film"
set logscale xy
set key top left
fits = dir.'/eps_fit.dat'
fitv(c, k) = system("awk 'NF == 11 && $1 == \"".c."\" { print $".k." }' ".fits." 2>/dev/null | head -1")
num(v) = strlen(v) > 0 && v ne "nan" && v ne "-nan" ? real(v) : 0
ao = num(fitv("open", 5)); bo = num(fitv("open", 6)); ac = num(fitv("closed", 5)); bc = num(fitv("closed", 6))
set xrange [0.007:0.06]
plot (have(fits) ? '< awk ''NF == 7 && $1 == "open"'' '.fits : '/dev/null') u 3:5 w p pt 7 ps 1.5 lc rgb "#2b3a8c" title 'open', \
     (have(fits) ? '< awk ''NF == 7 && $1 == "closed"'' '.fits : '/dev/null') u 3:5 w p pt 5 ps 1.5 lc rgb "#d7301f" title 'closed', \
     (ao > 0 ? ao * x**bo : 1/0) w l lc rgb "#2b3a8c" title (ao > 0 ? sprintf("%.3g eps^{%.2f}", ao, bo) : ''), \
     (ac > 0 ? ac * x**bc : 1/0) w l dt 2 lc rgb "#d7301f" title (ac > 0 ? sprintf("%.3g eps^{%.2f}", ac, bc) : '')
unset multiplot
