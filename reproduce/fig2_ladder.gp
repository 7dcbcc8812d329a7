# Speed against accuracy for Fig. 2: gnuplot -e "dir='reports/fig2'" reproduce/fig2_ladder.gp
if (!exists("dir")) dir = 'reports/fig2'
set terminal pngcairo size 900,600 font ",11"
set output dir.'/convergence.png'
set title "Fig. 2 resolution ladder: cell speed at the end against wall time"
set logscale xy
set xlabel "wall time (s, 2 cores)"
set ylabel "|u_{cell} - u_{finest}| / |u_{finest}|"
set grid lc rgb "#dddddd"
set key top right
set format y "10^{%L}"
# the finest run has zero difference and is left out of the log plot
plot dir.'/convergence.dat' u 5:($7 > 0 ? $7 : 1/0) w p pt 7 ps 1.5 lc rgb "#b2182b" title "runs", \
     dir.'/convergence.dat' u 5:($7 > 0 ? $7 : 1/0):(sprintf("eps %s, h %s, dt %s", strcol(3), strcol(1), strcol(2))) \
        w labels offset 0,1 font ",8" notitle, \
     0.02 w l dt 2 lc rgb "black" title "2%"
