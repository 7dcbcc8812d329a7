# Picture of `pfcell demo`: gnuplot -e "dir='out/demo'" reproduce/demo_stokes.gp
if (!exists("dir")) dir = 'out/demo'
set terminal pngcairo size 1200,700 font ",11"
set output dir.'/demo.png'
set multiplot layout 2,1 title "pfcell demo: Poiseuille inflow past a frozen cigar cell with a viscous cortex (nu = 1)"
set view map
set size ratio -1
set xrange [-6:6]
set yrange [-1:1]
set xlabel "z"
set ylabel "rho"
set cblabel "u_z"
set palette rgbformulae 33,13,10
set contour base
set cntrparam levels discrete 0.5
unset clabel
set pm3d explicit at b
unset surface
set table dir.'/phi_contour.tmp'
splot dir.'/flow.dat' u 1:2:6 w l
unset table
unset contour
unset contour
set surface
# mirror the half plane so the channel is shown whole
splot dir.'/flow.dat' u 1:2:3 w pm3d notitle, \
      dir.'/flow.dat' u 1:(-$2):3 w pm3d notitle, \
      dir.'/phi_contour.tmp' u 1:2:(0) w l lw 2 lc rgb "black" title "phi = 0.5", \
      dir.'/phi_contour.tmp' u 1:(-$2):(0) w l lw 2 lc rgb "black" notitle, \
      dir.'/flow.dat' every 3:12 u 1:2:(0):($3*0.12):($4*0.12):(0) w vectors lc rgb "white" notitle
unset pm3d
unset view
set size noratio
set autoscale
set xrange [-6:6]
set ylabel "u_z on the axis"
set y2label "p on the axis"
set ytics nomirror
set y2tics
set key top right
plot dir.'/centreline.dat' u 1:2 w l lw 2 title "u_z(z, 0)", \
     dir.'/centreline.dat' u 1:3 axes x1y2 w l lw 2 title "p(z, 0)"
unset multiplot
