# Snapshots of one run: gnuplot's  call 'reproduce/snapshot.gp' RUN_DIR PNG_PREFIX LABEL
# For every RUN_DIR/snap_tT.dat (reproduce/figure.c: the grid snapshots with arrows_tT.dat and
# surface_tT.dat) draws PNG_PREFIX_tT.png: phi (grey), the surface coloured by c, the flow as
# arrows (lab frame), the wall as black lines (R(z) from the grid file's header: sloped in Fig. 5;
# radius 1, straight, for files without it); used by fig2.gp to fig6.gp.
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
  zl = STATS_min
  zr = STATS_max
  set xrange [zl:zr]
  stats sf u 5 nooutput
  set cbrange [STATS_min:STATS_max]
  w0 = system("sed -n '1s/.*wall R(z) = \\([^ ]*\\) + \\([^ ]*\\) z.*/\\1/p' ".s)
  w1 = system("sed -n '1s/.*wall R(z) = \\([^ ]*\\) + \\([^ ]*\\) z.*/\\2/p' ".s)
  w0 = strlen(w0) > 0 ? real(w0) : 1.0
  w1 = strlen(w1) > 0 ? real(w1) : 0.0
  wmax = w0 + w1 * zl > w0 + w1 * zr ? w0 + w1 * zl : w0 + w1 * zr
  set yrange [-wmax:wmax]
  set title sprintf("%s, %s: phi (grey), c on the surface (colour), flow (arrows; longest = |u| %.3g), lab frame", snap_label, tag, umax) noenhanced
  set output snap_png.'_'.tag.'.png'
  set arrow 1 from first zl, first (w0 + w1 * zl) to first zr, first (w0 + w1 * zr) nohead lw 3 lc rgb "black" front
  set arrow 2 from first zl, first -(w0 + w1 * zl) to first zr, first -(w0 + w1 * zr) nohead lw 3 lc rgb "black" front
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
