# Picture of one pfcell run: gnuplot -e "dir='out/polarised'" reproduce/run.gp -> dir/run.png
# Top: the cell outline (phi = 1/2, mirrored about the axis) at five times, coloured by the
# myosin concentration c; bottom: the cell speed u_cell and the polarity c_R - c_L against t.
# Reads dir/timeseries.dat and the surface profiles dir/profiles/surface_N.dat (N = step).
if (!exists("dir")) dir = 'out/polarised'
ts = dir.'/timeseries.dat'
stats ts u 1 nooutput
nend = STATS_max
# steps between table rows: the second row's step (a start-up ramp's window has no rows, so the
# row count does not give it)
tab = 1
if (STATS_records > 1) { stats ts u 1 every ::1::1 nooutput; tab = STATS_max }
set terminal pngcairo size 1200,800 font ",11"
set output dir.'/run.png'
set multiplot layout 2,1 title sprintf("pfcell run %s: cell outlines at t = 0, 1/4, 1/2, 3/4 and 1 of the run (the leftmost last)", dir) noenhanced
set size ratio -1
set xlabel "z"
set ylabel "rho"
set cblabel "c"
set palette rgbformulae 33,13,10
set key off
prof(k) = sprintf("%s/profiles/surface_%08d.dat", dir, k)
step(i) = tab * int(i * nend / 4.0 / tab + 0.5)  # the table row nearest to i/4 of the run
plot for [i=0:4] prof(step(i)) u 3:4:5 w l lw 3 lc palette, \
     for [i=0:4] prof(step(i)) u 3:(-$4):5 w l lw 3 lc palette
set size noratio
set xlabel "t"
set ylabel "u_cell" noenhanced
set y2label "c_R - c_L" noenhanced
set ytics nomirror
set y2tics
set key top right
# the first row's velocity is the unsolved initial u = 0: from the second row on
plot ts every ::1 u 2:5 w l lw 2 title "u_cell" noenhanced, ts u 2:($11 - $10) axes x1y2 w l lw 2 dt 2 title "c_R - c_L" noenhanced
unset multiplot
