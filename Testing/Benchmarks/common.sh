# Shell helpers of the benchmark scripts (sourced, not run).

# The value of the field NAME= of a benchmark line on stdin.
field() { sed -n "s/.* $1=\([0-9.]*\) .*/\1/p"; }
# The median of the numbers on stdin, one per line ("-" for none).
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
