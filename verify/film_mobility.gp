# Marangoni mobility of the side against the wall film: gnuplot -e "dir='reports/verify'" verify/film_mobility.gp
if (!exists("dir")) dir = 'reports/verify'
set terminal pngcairo size 800,560 font ",11"
set output dir.'/film_mobility.png'
set title "Side mobility M = u_z / (Pe dc/dz) against the wall film d (one step of fig2.ini)"
set xlabel "film thickness d"
set ylabel "M"
set grid lc rgb "#dddddd"
set key top left
f = dir.'/film_mobility.dat'
plot f u ($1 == 0.04 && $3 == $1 / 2 ? $2 : 1/0):8 w lp pt 7 lc rgb "#1b7837" title "eps 0.04", \
     f u ($1 == 0.02 && $3 == $1 / 2 ? $2 : 1/0):8 w lp pt 5 lc rgb "#2166ac" title "eps 0.02", \
     f u ($1 == 0.01 && $3 == $1 / 2 ? $2 : 1/0):8 w lp pt 9 lc rgb "#b2182b" title "eps 0.01"
