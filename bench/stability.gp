# Stability map (bench/stability.sh): gnuplot -e "dat='reports/bench/stability.dat'; png='...png'" stability.gp
# One panel per eps: dt against h_int, log-log; filled: reached t = 0.5 with a Courant number
# <= 2; open: reached t = 0.5 only because the Courant guard just warned (above 2; such runs are
# far off); crosses: stopped by a guard; euler, bdf2 (shifted right by 6%) and the figures'
# method (euler with a sub-stepped start to t = 0.5, run to t = 1; shifted left by 6%) side by side.
if (!exists("dat")) dat = 'reports/bench/stability.dat'
if (!exists("png")) png = 'reports/bench/stability.png'
set terminal pngcairo size 1200,550 font ",11"
set output png
set multiplot layout 1,2 title "Stability of the Fig. 2 step from the polarised start (to t = 0.5; figures' method: to t = 1)"
set logscale xy
set xlabel "h_int" noenhanced
set ylabel "dt"
set xrange [0.007:0.06]
set yrange [0.0005:0.06]
set key bottom right font ",9" samplen 1
set grid
do for [e in "0.04 0.02"] {
  set title sprintf("eps = %s", e)
  # class 2: stable, Courant <= 2; 1: reached t = 0.5 with Courant > 2; 0: stopped by a guard
  cls(dummy) = $5 == 0 ? 0 : ($9 > 2 ? 1 : 2)
  sel(s, c) = (strcol(1) eq e && strcol(4) eq s && cls(0) == c) ? $3 : NaN
  plot dat u 2:(sel("euler", 2)) w p pt 7 ps 1.6 lc rgb "#1f77b4" title "euler, stable", \
       dat u 2:(sel("euler", 1)) w p pt 6 ps 1.6 lw 2 lc rgb "#1f77b4" title "euler, ran with Courant > 2", \
       dat u 2:(sel("euler", 0)) w p pt 2 ps 1.6 lw 2 lc rgb "#1f77b4" title "euler, blew up", \
       dat u ($2 * 1.06):(sel("bdf2", 2)) w p pt 5 ps 1.4 lc rgb "#d62728" title "bdf2, stable", \
       dat u ($2 * 1.06):(sel("bdf2", 1)) w p pt 4 ps 1.4 lw 2 lc rgb "#d62728" title "bdf2, ran with Courant > 2", \
       dat u ($2 * 1.06):(sel("bdf2", 0)) w p pt 3 ps 1.6 lw 2 lc rgb "#d62728" title "bdf2, blew up", \
       dat u ($2 * 0.94):(sel("figures", 2)) w p pt 9 ps 1.6 lc rgb "#2ca02c" title "figures' method, stable", \
       dat u ($2 * 0.94):(sel("figures", 1)) w p pt 8 ps 1.6 lw 2 lc rgb "#2ca02c" title "figures' method, Courant > 2", \
       dat u ($2 * 0.94):(sel("figures", 0)) w p pt 1 ps 1.6 lw 2 lc rgb "#2ca02c" title "figures' method, blew up", \
       x w l dt 2 lc rgb "gray" title "dt = h_int" noenhanced
}
unset multiplot
