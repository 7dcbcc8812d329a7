# Snapshots of one run: gnuplot's  call 'reproduce/snapshot.gp' RUN_DIR PNG_PREFIX LABEL
# For every RUN_DIR/snap_tT.dat (reproduce/figure.c: the grid snapshots with arrows_tT.dat and
# surface_tT.dat) draws PNG_PREFIX_tT.png: phi (grey), the surface coloured by c, the flow as
# arrows (lab frame), the wall as black lines; used by fig2.gp, fig4.gp and fig5.gp.
snap_dir = ARG1
snap_png = ARG2
snap_label = ARG3
set terminal pngcairo size 1400,460 font ",11"
set view map
set size ratio -1
set palette defined (0 "#2b3a8c", 0.5 "#f7f7f7", 1 "#b2182b")
set cblabel "c on the surface"
set xlabel "z"
set ylabel "rho"
set key off
snap_g(x) = 255 * (1 - 0.3 * x)
snaps = system("ls ".snap_dir."/snap_t*.dat 2>/dev/null")
do for [s in snaps] {
  tag = substr(s, strstrt(s, "snap_t") + 5, strlen(s) - 4)
  a = snap_dir.'/arrows_'.tag.'.dat'
  sf = snap_dir.'/surface_'.tag.'.dat'
  set yrange [*:*]
  set xrange [*:*]
  stats a u (sqrt($3**2 + $4**2)) nooutput
  sc = STATS_max > 0 ? 0.09 / STATS_max : 1
  umax = STATS_max
  stats s u 1 nooutput
  set xrange [STATS_min:STATS_max]
  stats sf u 5 nooutput
  set cbrange [STATS_min:STATS_max]
  set yrange [-1:1]
  set title sprintf("%s, %s: phi (grey), c on the surface (colour), flow (arrows; longest = |u| %.3g), lab frame", snap_label, tag, umax) noenhanced
  set output snap_png.'_'.tag.'.png'
  set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead lw 3 lc rgb "black" front
  set arrow 2 from graph 0, first -1 to graph 1, first -1 nohead lw 3 lc rgb "black" front
  plot s u 1:2:(snap_g($3)):(snap_g($3)):(snap_g($3)) w rgbimage notitle, \
       s u 1:(-$2):(snap_g($3)):(snap_g($3)):(snap_g($3)) w rgbimage notitle, \
       a u 1:2:($3 * sc):($4 * sc) w vectors head size 0.02,20 filled lc rgb "#222222", \
       a u 1:(-$2):($3 * sc):(-$4 * sc) w vectors head size 0.02,20 filled lc rgb "#222222", \
       sf u 3:4:5 w l lw 5 lc palette, \
       sf u 3:(-$4):5 w l lw 5 lc palette
  unset arrow 1
  unset arrow 2
}
unset view
set size noratio
unset xrange
unset yrange
unset cbrange
set key on
