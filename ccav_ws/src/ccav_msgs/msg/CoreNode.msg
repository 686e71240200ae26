# A core node shared by two connected gamma-rate cells (paper, section III-A): a common road
# intersection, the midpoint of a common road-segment overlap that contains no intersection, or
# (cell rule "coverage") the point inside a segment where one cell's run ends and the other's
# begins.

int64 NONE = -1

int32 neighbour_cell_id           # the neighbour's cell_id
int64 intersection_id             # the common intersection, or NONE
int64 segment_id                  # the segment holding the overlap midpoint, or NONE
float64 offset_m                  # midpoint offset along segment_id; NaN for an intersection
geometry_msgs/Point position      # map frame, metres
