# pilots.gp: u_cell against t for every guidance pilot (reproduce/pilots.sh); dir='reports/pilots'
# One panel per mode; blue: the cue as in the figure's scene, green: its mirror, grey: the passive
# droplet, orange: the figures' method (r02f); line type by rung (solid r02, dash-dot r02e and
# r02f, dashed r03, dotted r04).
set terminal pngcairo size 1500,900 font ",10"
set output dir.'/pilots.png'
set multiplot layout 2,3 title "Guidance pilots: uniform start, u_{cell}(t) (blue: cue, green: mirror, grey: passive, orange: figures' method; solid eps 0.02, dash-dot eps = h_{int} = 0.02, dashed 0.03, dotted 0.04)"
set xlabel 't'
set ylabel 'u_{cell}'
set grid
set key off
col(k, r) = r eq 'r02f' ? '#e07b00' : k eq 'fwd' ? '#1f5fbf' : k eq 'mir' ? '#2a9d3a' : '#888888'
dt(r) = r eq 'r02' ? 1 : (r eq 'r02e' || r eq 'r02f') ? 4 : r eq 'r03' ? 2 : 3
field(f, n) = system(sprintf("basename %s | cut -d_ -f%d", f, n)) # of a run's name: 2 kind, 3 rung
do for [mode in "friction viscosity inflow pressure slant twocell"] {
  set title mode
  files = system("ls -d ".dir."/runs/".mode."_* 2>/dev/null")
  if (strlen(files) == 0) { set label 1 "no runs yet" at graph 0.4, 0.5; plot [0:12] NaN; unset label 1; continue }
  plot for [f in files] f.'/timeseries.dat' using 2:5 with lines \
    lc rgb col(field(f, 2), field(f, 3)) dt dt(field(f, 3)) lw 1.5
}
unset multiplot
