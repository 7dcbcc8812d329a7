# Snapshots of one run: gnuplot's  call 'reproduce/snapshot.gp' RUN_DIR PNG_PREFIX LABEL
# For every RUN_DIR/snap_tT.dat (reproduce/figure.c: the grid snapshots with arrows_tT.dat and
# surface_tT.dat) draws PNG_PREFIX_tT.png: phi (grey), the surface coloured by c, the flow as
# arrows (lab frame), the wall as black lines (R(z) from the grid file's header: sloped in Fig. 5;
# radius 1, straight, for files without it); used by fig2.gp to fig6.gp.  Its variables are snap_*,
# so that a caller's own (tag, s, a) survive the call.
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
do for [snap_f in snaps] {
  snap_tag = substr(snap_f, strstrt(snap_f, "snap_t") + 5, strlen(snap_f) - 4)
  snap_a = snap_dir.'/arrows_'.snap_tag.'.dat'
  snap_sf = snap_dir.'/surface_'.snap_tag.'.dat'
  set yrange [*:*]
  set xrange [*:*]
  stats snap_a u (sqrt($3**2 + $4**2)) nooutput
  snap_sc = STATS_max > 0 ? 0.09 / STATS_max : 1
  snap_umax = STATS_max
  stats snap_f u 1 nooutput
  snap_zl = STATS_min
  snap_zr = STATS_max
  set xrange [snap_zl:snap_zr]
  stats snap_sf u 5 nooutput
  set cbrange [STATS_min:STATS_max]
  snap_w0 = system("sed -n '1s/.*wall R(z) = \\([^ ]*\\) + \\([^ ]*\\) z.*/\\1/p' ".snap_f)
  snap_w1 = system("sed -n '1s/.*wall R(z) = \\([^ ]*\\) + \\([^ ]*\\) z.*/\\2/p' ".snap_f)
  snap_w0 = strlen(snap_w0) > 0 ? real(snap_w0) : 1.0
  snap_w1 = strlen(snap_w1) > 0 ? real(snap_w1) : 0.0
  snap_wmax = snap_w0 + snap_w1 * snap_zl > snap_w0 + snap_w1 * snap_zr ? snap_w0 + snap_w1 * snap_zl : snap_w0 + snap_w1 * snap_zr
  set yrange [-snap_wmax:snap_wmax]
  set title sprintf("%s, %s: phi (grey), c on the surface (colour), flow (arrows; longest = |u| %.3g), lab frame", snap_label, snap_tag, snap_umax) noenhanced
  set output snap_png.'_'.snap_tag.'.png'
  set arrow 1 from first snap_zl, first (snap_w0 + snap_w1 * snap_zl) to first snap_zr, first (snap_w0 + snap_w1 * snap_zr) nohead lw 3 lc rgb "black" front
  set arrow 2 from first snap_zl, first -(snap_w0 + snap_w1 * snap_zl) to first snap_zr, first -(snap_w0 + snap_w1 * snap_zr) nohead lw 3 lc rgb "black" front
  plot snap_f u 1:2:(snap_g($3)):(snap_g($3)):(snap_g($3)) w rgbimage notitle, \
       snap_f u 1:(-$2):(snap_g($3)):(snap_g($3)):(snap_g($3)) w rgbimage notitle, \
       snap_a u 1:2:($3 * snap_sc):($4 * snap_sc) w vectors head size 0.02,20 filled lc rgb "#222222", \
       snap_a u 1:(-$2):($3 * snap_sc):(-$4 * snap_sc) w vectors head size 0.02,20 filled lc rgb "#222222", \
       snap_sf u 3:4:5 w l lw 5 lc palette, \
       snap_sf u 3:(-$4):5 w l lw 5 lc palette
  unset arrow 1
  unset arrow 2
}
unset view
set size noratio
unset xrange
unset yrange
unset cbrange
set key on
