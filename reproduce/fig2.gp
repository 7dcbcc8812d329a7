# Fig. 2: gnuplot -e "dir='reports/fig2'" reproduce/fig2.gp  (tables written by reproduce/figure.c, reproduce/figures/fig2.ini)
if (!exists("dir")) dir = 'reports/fig2'
cases = "caseI caseII"
set terminal pngcairo size 1200,760 font ",11"
set key top left
set grid lc rgb "#dddddd"

# (c) velocities of the cell ends
set output dir.'/fig2_ends.png'
set multiplot layout 2,1 title "Velocity of the cell ends (fluid velocity on the axis where phi = 1/2)"
do for [k=1:2] {
  c = word(cases, k)
  set title sprintf("%s (seed %s)", c, system("awk '/^seed/ {print $3}' ".dir."/".c."/scene.ini")) offset 0,-0.5
  set xlabel "t"
  set ylabel "u"
  plot dir.'/'.c.'/timeseries.dat' u 2:8 w l dt 3 lw 2 lc rgb "#1f5fbf" title "left end", \
       dir.'/'.c.'/timeseries.dat' u 2:9 w l dt 2 lw 2 lc rgb "#2a9d3a" title "right end"
}
unset multiplot

# cell speed
set output dir.'/fig2_speed.png'
set terminal pngcairo size 1000,500 font ",11"
set title "Cell speed u_{cell} = int phi u_z dx / V(0)"
set ylabel "u_{cell}"
plot dir.'/caseI/timeseries.dat' u 2:5 w l lw 2 lc rgb "#b2182b" title "case I", \
     dir.'/caseII/timeseries.dat' u 2:5 w l lw 2 lc rgb "#2b3a8c" title "case II", \
     0 w l lc rgb "black" notitle

# (d) concentration along the surface at several times; the runs' surface_t*.dat are the driver's
# (reproduce/figure.c) and stay out of git, so a fresh clone keeps the committed picture
have_profiles = system("ls ".dir."/caseI/surface_t*.dat ".dir."/caseII/surface_t*.dat 2>/dev/null | wc -l") + 0
if (have_profiles == 0) {
  print "fig2.gp: no surface_t*.dat in ".dir."/case*: fig2_profiles.png is left as it is"
} else {
  set output dir.'/fig2_profiles.png'
  set terminal pngcairo size 1200,760 font ",11"
  set multiplot layout 2,1 title "Myosin concentration c along the surface (phi = 1/2 contour) against z"
  set key top right
  do for [k=1:2] {
    c = word(cases, k)
    files = system("ls ".dir."/".c."/surface_t*.dat 2>/dev/null | awk -F surface_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
    set title sprintf("%s (seed %s)", c, system("awk '/^seed/ {print $3}' ".dir."/".c."/scene.ini")) offset 0,-0.5
    set xlabel "z"
    set ylabel "c"
    plot for [f in files] f u 3:5 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4)
  }
  unset multiplot
}

# (b, e) snapshots: phi (grey), the surface coloured by c, the flow as arrows (lab frame)
do for [k=1:2] {
  c = word(cases, k)
  call 'reproduce/snapshot.gp' dir.'/'.c dir.'/fig2_'.c c
}
