# Speed against accuracy for Fig. 2: gnuplot -e "dir='reports/fig2'; tab='convergence'" reproduce/fig2_ladder.gp
if (!exists("dir")) dir = 'reports/fig2'
if (!exists("tab")) tab = 'convergence'
if (!exists("what")) what = 'cell speed'
set terminal pngcairo size 900,600 font ",11"
set output dir.'/'.tab.'.png'
set title "Fig. 2 resolution ladder (".what.") against wall time"
set logscale xy
set offsets graph 0.05, graph 0.05, graph 0.08, graph 0.08
set xlabel "wall time: sum of the step times (s, one process)"
set ylabel "|u_{cell} - u_{finest}| / |u_{finest}|"
set grid lc rgb "#dddddd"
set key top right
set format y "10^{%L}"
# the finest run has zero difference and is left out of the log plot; labels alternate above,
# below and left of their points so that neighbours do not overlap
lab(x) = sprintf("eps %s, h %s, dt %s", strcol(3), strcol(1), strcol(2))
plot dir.'/'.tab.'.dat' u 5:($7 > 0 ? $7 : 1/0) w p pt 7 ps 1.5 lc rgb "#b2182b" title "runs", \
     dir.'/'.tab.'.dat' u 5:($7 > 0 && int($0) % 3 == 0 ? $7 : 1/0):(lab(0)) w labels offset 0,1 font ",8" notitle, \
     dir.'/'.tab.'.dat' u 5:($7 > 0 && int($0) % 3 == 1 ? $7 : 1/0):(lab(0)) w labels offset 0,-1 font ",8" notitle, \
     dir.'/'.tab.'.dat' u 5:($7 > 0 && int($0) % 3 == 2 ? $7 : 1/0):(lab(0)) w labels right offset -1,0 font ",8" notitle, \
     0.02 w l dt 2 lc rgb "black" title "2%"
