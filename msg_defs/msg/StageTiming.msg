# Wall-clock duration of one pipeline stage.

# Stage name ("parse", "ground", "generate_left", "generate_right", "select", "ik").
string stage
# Duration, seconds.
float64 duration_s
