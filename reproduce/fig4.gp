# Fig. 4: gnuplot -e "dir='reports/fig4'" reproduce/fig4.gp  (runs: reproduce/figures/fig4.ini).
# (a) snapshots at t = 3 of the first seed at u_in 0.1 and p_left 5; (b) c along the surface and
# (c) u_z along the centreline at the profile times, same runs; (d) u_cell against t for both
# inflows, active solid (every seed), passive dashed; (e) the same for both pressure drops.
# fig4_length.png: seed 1 in the channels of 12 and 24 (decisions 28).
if (!exists("dir")) dir = 'reports/fig4'
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
cases = "inflow_active_u01_s1 pressure_active_p5_s1"
labels = "inflow u_in 0.1, seed 1|pressure p_left 5, seed 1"
label(k) = system("echo '".labels."' | cut -d'|' -f".k)
do for [k = 1:2] {
  r = dir.'/runs/'.word(cases, k)
  if (have(r.'/timeseries.dat')) { call 'reproduce/snapshot.gp' r dir.'/fig4_'.word(cases, k) label(k) }
}
set terminal pngcairo size 1400,760 font ",11"
set grid lc rgb "#dddddd"
set output dir.'/fig4_profiles.png'
set multiplot layout 2,2 title "Fig. 4 (b) c along the surface, (c) u_z along the centreline (rho = 0)"
do for [k = 1:2] {
  r = dir.'/runs/'.word(cases, k)
  files = system("ls ".r."/surface_t*.dat 2>/dev/null | awk -F surface_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
  set title '(b) '.label(k) noenhanced
  set xlabel "z"
  set ylabel "c"
  set key top right font ",9"
  if (words(files) > 0) {
    plot for [f in files] f u 3:5 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4)
  } else { plot 0 w l lc rgb "#bbbbbb" title "no tables yet" }
}
do for [k = 1:2] {
  r = dir.'/runs/'.word(cases, k)
  files = system("ls ".r."/centreline_t*.dat 2>/dev/null | awk -F centreline_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
  set title '(c) '.label(k) noenhanced
  set xlabel "z"
  set ylabel "u_z on the axis"
  if (words(files) > 0) {
    plot for [f in files] f u 1:2 w l lw 2 title "t = ".substr(f, strstrt(f, "centreline_t") + 12, strlen(f) - 4)
  } else { plot 0 w l lc rgb "#bbbbbb" title "no tables yet" }
}
unset multiplot

set terminal pngcairo size 1400,500 font ",11"
set output dir.'/fig4_speed.png'
set multiplot layout 1,2 title "Fig. 4: u_{cell}, active (solid, every seed) and passive droplet (dashed)"
drives = "inflow pressure"
lev1 = "u01 p5"
lev2 = "u025 p10"
name1 = "u_in 0.1|p_left 5"
name2 = "u_in 0.25|p_left 10"
do for [d = 1:2] {
  D = word(drives, d)
  set title sprintf("(%s) %s", d == 1 ? "d" : "e", D)
  set xlabel "t"
  set ylabel "u_{cell}"
  set xrange [0:*]
  set key top left font ",9"
  n1 = system("echo '".name1."' | cut -d'|' -f".d)
  n2 = system("echo '".name2."' | cut -d'|' -f".d)
  plot for [s = 1:3] (f = dir.'/runs/'.D.'_active_'.word(lev1, d).'_s'.s.'/timeseries.dat', have(f) ? f : '/dev/null') \
         u 2:5 w l lw 2 lc rgb "#2b3a8c" title (s == 1 ? n1 : ''), \
       for [s = 1:3] (f = dir.'/runs/'.D.'_active_'.word(lev2, d).'_s'.s.'/timeseries.dat', have(f) ? f : '/dev/null') \
         u 2:5 w l lw 2 lc rgb "#d7301f" title (s == 1 ? n2 : ''), \
       (f = dir.'/runs/'.D.'_passive_'.word(lev1, d).'/timeseries.dat', have(f) ? f : '/dev/null') \
         u 2:5 w l lw 2 dt 2 lc rgb "#2b3a8c" title 'passive, '.n1, \
       (f = dir.'/runs/'.D.'_passive_'.word(lev2, d).'/timeseries.dat', have(f) ? f : '/dev/null') \
         u 2:5 w l lw 2 dt 2 lc rgb "#d7301f" title 'passive, '.n2, \
       0 w l lc rgb "black" notitle
}
unset multiplot

# The channel length (decisions 28): seed 1 in the channel of 12 (the figure's) and of 24, to t = 16
set terminal pngcairo size 900,520 font ",11"
set output dir.'/fig4_length.png'
set title "Fig. 4, channel length (seed 1): length 12 solid (ends one radius from the end), 24 dashed"
set xlabel "t"
set ylabel "u_{cell}"
set xrange [0:*]
set key top left font ",9"
rf(n) = (f = dir.'/runs/'.n.'/timeseries.dat', have(f) ? f : '/dev/null')
plot rf('inflow_active_u025_s1') u 2:5 w l lw 2 lc rgb "#2b3a8c" title 'inflow u_in 0.25, length 12', \
     rf('inflow_long_u025_s1') u 2:5 w l lw 2 dt 2 lc rgb "#2b3a8c" title 'inflow u_in 0.25, length 24', \
     rf('pressure_active_p10_s1') u 2:5 w l lw 2 lc rgb "#d7301f" title 'p_left 10, length 12', \
     rf('pressure_long_p20_s1') u 2:5 w l lw 2 dt 2 lc rgb "#d7301f" title 'p_left 20, length 24 (the same gradient)', \
     rf('pressure_long_p10_s1') u 2:5 w l lw 2 dt 3 lc rgb "#fc8d59" title 'p_left 10, length 24 (the same drop)', \
     rf('pressure_active_p5_s1') u 2:5 w l lw 2 lc rgb "#238b45" title 'p_left 5, length 12', \
     0 w l lc rgb "black" notitle
