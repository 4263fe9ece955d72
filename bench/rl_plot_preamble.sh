# Sourced by bench/rl_plot.sh and bench/rl_seed_plot.sh: the gnuplot settings their figures share.

# Prints the gnuplot lines that draw a return-against-timesteps figure into the PNG $1 under the title $2.
rl_plot_preamble() {
  cat <<GP
set terminal pngcairo size 800,450 font ",11"
set output "$1"
set xlabel "timesteps"
set ylabel "evaluation return (20 episodes)"
set title "$2"
set grid
set rmargin 6
GP
}
