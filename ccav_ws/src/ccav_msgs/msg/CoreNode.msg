# A core node shared by two connected gamma-rate cells (paper, section III-A): a common road
# intersection, or the midpoint of a common road-segment overlap that contains no intersection.

int64 NONE = -1

int32 neighbour_bs_id
int64 intersection_id             # the common intersection, or NONE
int64 segment_id                  # the segment holding the overlap midpoint, or NONE
float64 offset_m                  # midpoint offset along segment_id; NaN for an intersection
geometry_msgs/Point position      # map frame, metres
