# gnuplot -e "datafile='reports/bench/adapt.dat'; outfile='reports/bench/adapt.png'" bench/adapt.gp
set terminal pngcairo size 900,600 font ",11"
set output outfile
set logscale xy
set xlabel "triangles"
set ylabel "seconds"
set key top left
set grid
set title "Adaptive remesh: rebuild from the macro mesh and transfer of 6 P2 + 1 P1 fields"
f(x) = a * x**b
a = 1e-6; b = 1
fit [20000:*] f(x) datafile u 1:2 via a, b
g(x) = c * x**d
c = 1e-7; d = 1
fit [20000:*] g(x) datafile u 1:3 via c, d
plot datafile u 1:2 w lp pt 7 title sprintf("rebuild (exponent %.2f)", b), \
     datafile u 1:3 w lp pt 5 title sprintf("transfer (exponent %.2f)", d), \
     f(x) w l dt 2 lc 1 notitle, g(x) w l dt 2 lc 2 notitle
