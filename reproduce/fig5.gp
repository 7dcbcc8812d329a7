# Fig. 5: gnuplot -e "dir='reports/fig5'" reproduce/fig5.gp  (runs: reproduce/figures/fig5.ini).
# (a) snapshots at t = 0.75 and 8 of seed 1; (b) its outlines at the profile times with the wall;
# (c) the velocities of its two ends; (d) c along its surface at the profile times; (e) u_cell of
# every seed and of the passive droplet (dashed) and the mirrored channel (dotted).
if (!exists("dir")) dir = 'reports/fig5'
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
r = dir.'/runs/slant_active_s1'
if (have(r.'/timeseries.dat')) { call 'reproduce/snapshot.gp' r dir.'/fig5_slant_active_s1' 'slant 1 degree, seed 1' }
set terminal pngcairo size 1400,760 font ",11"
set grid lc rgb "#dddddd"
set output dir.'/fig5_cell.png'
set multiplot layout 2,2 title "Fig. 5, seed 1 (wider on the right, 1 degree)"
files = system("ls ".r."/surface_t*.dat 2>/dev/null | awk -F surface_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
set title "(b) phi = 1/2 outlines and the wall"
set xlabel "z"
set ylabel "rho"
set key top left font ",9"
slope = tan(pi / 180)
if (words(files) > 0) {
  plot for [f in files] f u 3:4 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4), \
       1 + slope * x w l lc rgb "black" title 'wall'
} else { plot 1 + slope * x w l lc rgb "black" title 'wall' }
set title "(c) velocity of the cell ends"
set xlabel "t"
set ylabel "u"
plot (have(r.'/timeseries.dat') ? r.'/timeseries.dat' : '/dev/null') u 2:8 w l lw 2 title 'left end', \
     (have(r.'/timeseries.dat') ? r.'/timeseries.dat' : '/dev/null') u 2:9 w l lw 2 title 'right end', 0 w l lc rgb "black" notitle
set title "(d) c along the surface"
set xlabel "z"
set ylabel "c"
if (words(files) > 0) {
  plot for [f in files] f u 3:5 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4)
} else { plot 0 w l lc rgb "#bbbbbb" title "no tables yet" }
set title "(e) u_{cell}: seeds (solid), passive (dashed), mirrored channel (dotted)"
set xlabel "t"
set ylabel "u_{cell}"
set key off
plot for [s = 1:10] (f = dir.'/runs/slant_active_s'.s.'/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 1.5 lc rgb "#2b3a8c", \
     (f = dir.'/runs/slant_passive/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 2 dt 2 lc rgb "#d7301f", \
     (f = dir.'/runs/slant_mirror_s1/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 2 dt 3 lc rgb "#2a9d3a", \
     0 w l lc rgb "black" notitle
unset multiplot
