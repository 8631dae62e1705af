# One target region for one arm: a named part, optionally one half of it.

string SPLIT_NONE=""
string SPLIT_HALF_A="half_a"
string SPLIT_HALF_B="half_b"

# Semantic part name from the vocabulary (e.g. "handle"); empty = the whole object.
string part
# Geometric split of the part along its principal axis: SPLIT_NONE, SPLIT_HALF_A or SPLIT_HALF_B.
string split
# Index among repeated parts of the same name (e.g. the pot's handle 0 or 1); -1 = any.
int32 part_instance -1
