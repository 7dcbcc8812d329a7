# Fig. 6: gnuplot -e "dir='reports/fig6'" reproduce/fig6.gp  (runs: reproduce/figures/fig6.ini).
# Per Pe level and rung that has runs (fig6_PE_RUNG.png, snapshots fig6_PE_RUNG_s1_t*.png): (a) snapshots of seed 1 (snapshot.gp); (b) u_z on the centreline
# at the profile times; (c) the velocities of both ends of both cells (cells.dat), seed 1;
# (d) c along both surfaces at the profile times; (e) u_cell of both cells for every seed (cell 0
# the left one, solid; cell 1 dashed) and of the single cell (black).
if (!exists("dir")) dir = 'reports/fig6'
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
pes = "pe22 pe20"
if (!exists("rungs")) rungs = "m011 r02"
colours = "#2b3a8c #d7301f #2a9d3a #e6ab02"
col(k) = word(colours, k)
# the rows of one cell while both exist (cells.dat: one row per cell and time)
cell(f, k) = have(f) ? '< awk ''$3 == '.k.' && $4 == 2'' '.f : '/dev/null'
set grid lc rgb "#dddddd"
do for [rung in rungs] {
do for [p in pes] {
  r = dir.'/runs/pair_'.p.'_s1_'.rung
  if (have(r.'/timeseries.dat')) {
    call 'reproduce/snapshot.gp' r dir.'/fig6_'.p.'_'.rung.'_s1' 'two cells, '.p.', '.rung.', seed 1'
    set terminal pngcairo size 1400,1000 font ",11"
    set output dir.'/fig6_'.p.'_'.rung.'.png'
    set multiplot layout 2,2 title 'Fig. 6, two cells, '.p.', rung '.rung noenhanced
    files = system("ls ".r."/centreline_t*.dat 2>/dev/null | awk -F centreline_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
    set title "(b) u_z on the centreline, seed 1"
    set xlabel "z"
    set ylabel "u_z (rho = 0)"
    set key top left font ",9"
    if (words(files) > 0) {
      plot for [f in files] f u 1:2 w l lw 2 title "t = ".substr(f, strstrt(f, "centreline_t") + 12, strlen(f) - 4)
    } else { plot 0 w l lc rgb "#bbbbbb" title "no tables yet" }
    c = r.'/cells.dat'
    set title "(c) velocities of the cell ends, seed 1 (left cell solid, right cell dashed)"
    set xlabel "t"
    set ylabel "u"
    plot cell(c, 0) u 2:10 w l lw 2 lc rgb col(1) title 'left cell, left end', \
         cell(c, 0) u 2:11 w l lw 2 lc rgb col(2) title 'left cell, right end', \
         cell(c, 1) u 2:10 w l lw 2 dt 2 lc rgb col(1) title 'right cell, left end', \
         cell(c, 1) u 2:11 w l lw 2 dt 2 lc rgb col(2) title 'right cell, right end', \
         0 w l lc rgb "black" notitle
    files = system("ls ".r."/surface_t*.dat 2>/dev/null | awk -F surface_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
    set title "(d) c along both surfaces, seed 1"
    set xlabel "z"
    set ylabel "c"
    if (words(files) > 0) {
      plot for [f in files] f u 3:5 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4)
    } else { plot 0 w l lc rgb "#bbbbbb" title "no tables yet" }
    rp = dir.'/runs/single_polar_'.p.'_s1_'.rung.'/timeseries.dat'
    up = have(rp) ? system("awk '!/^#/ {t = $2; u = $5} END {printf \"%.3f at t = %g\", u, t}' ".rp) : ""
    set title "(e) u_{cell}: seeds 1 to 4 (colours; left cell solid, right dashed), single cell (black)".(have(rp) ? "\na lone cell from the polarised start: ".up : "")
    set ylabel "u_{cell}"
    set xlabel "t"
    set key off
    rs = dir.'/runs/single_'.p.'_s1_'.rung.'/timeseries.dat'
    plot for [s = 1:4] cell(dir.'/runs/pair_'.p.'_s'.s.'_'.rung.'/cells.dat', 0) u 2:7 w l lw 1.5 lc rgb col(s), \
         for [s = 1:4] cell(dir.'/runs/pair_'.p.'_s'.s.'_'.rung.'/cells.dat', 1) u 2:7 w l lw 1.5 dt 2 lc rgb col(s), \
         (have(rs) ? rs : '/dev/null') u 2:5 w l lw 2 lc rgb "black", 0 w l lc rgb "black" notitle
    unset multiplot
  }
}
}
