# Fig. 1 (bottom): gnuplot -e "dir='reports/fig1'" reproduce/fig1.gp
if (!exists("dir")) dir = 'reports/fig1'
set terminal pngcairo size 1400,420 font ",11"
set output dir.'/fig1_phase_field.png'
set title "Phase field phi of the cigar cell (eps = 0.02) in the channel of radius 1"
set view map
set size ratio -1
set xrange [-2.5:2.5]
set yrange [-1:1]
set xlabel "z"
set ylabel "rho"
set cbrange [0:1]
set cblabel "phi"
set palette defined (0 "#2b3a8c", 0.5 "#f7f7f7", 1 "#b2182b")
set arrow from -2.5,1 to 2.5,1 nohead lw 3 lc rgb "black" front
set arrow from -2.5,-1 to 2.5,-1 nohead lw 3 lc rgb "black" front
plot dir.'/phi_grid.dat' u 1:2:3 w image notitle, \
     dir.'/phi_grid.dat' u 1:(-$2):3 w image notitle, \
     dir.'/contour.dat' u 1:2 w l lw 1.5 lc rgb "black" title "phi = 1/2", \
     dir.'/contour.dat' u 1:(-$2) w l lw 1.5 lc rgb "black" notitle
unset arrow
set output dir.'/fig1_mesh.png'
set terminal pngcairo size 1400,900 font ",11"
set multiplot layout 2,1 title "Adaptive mesh: h_{int} = 5.52e-3 in 0.05 < phi < 0.95 (+ margin), h_{bulk} = 0.25, graded between"
set title "whole domain (computed half plane rho >= 0)"
set xrange [-6:6]
set yrange [0:1]
plot dir.'/mesh_edges.dat' u 1:2 w l lw 0.3 lc rgb "#333333" notitle
set title "zoom on the interface at the right cap"
set xrange [1.2:1.9]
set yrange [0:0.7]
plot dir.'/mesh_zoom.dat' u 1:2 w l lw 0.4 lc rgb "#333333" notitle, \
     dir.'/contour.dat' u 1:2 w l lw 2 lc rgb "#b2182b" title "phi = 1/2"
unset multiplot
