# The gamma-rate cell of one BS: the largest contiguous road area around it where
# P(downlink rate > gamma) >= 1 - epsilon (paper, section II-B).

int32 bs_id
geometry_msgs/Point bs_position   # map frame, metres
float64 gamma_mbps
float64 epsilon
int64[] intersection_ids          # road intersections inside the cell
SegmentCoverage[] segments        # covered part of every segment touching the cell
CoreNode[] core_nodes             # shared with each neighbouring (connected) cell
float64 covered_length_m          # total covered road length
uint64 revision                   # the map revision at which this cell last changed (0: unknown);
                                  # a receiver may keep its earlier copy of a cell whose bs_id and
                                  # revision repeat on the same stream (ccav_ros.conversions)
