# A gamma-rate cell: a contiguous road area where P(downlink rate > gamma) >= 1 - epsilon for
# BS bs_id (paper, section II-B). Cell rule "coverage" (default): every such area is a cell, so a
# BS may hold several (or none); rule "paper": the one area holding the BS, cell_id = bs_id.

int32 cell_id                     # the cell's index in GammaCellMap.cells
int32 bs_id
geometry_msgs/Point bs_position   # map frame, metres
float64 gamma_mbps
float64 epsilon
int64[] intersection_ids          # road intersections inside the cell
SegmentCoverage[] segments        # covered part of every segment touching the cell
CoreNode[] core_nodes             # shared with each neighbouring (connected) cell
float64 covered_length_m          # total covered road length
uint64 revision                   # the map revision at which this cell last changed (0: unknown);
                                  # a receiver may keep its earlier copy of a cell whose cell_id and
                                  # revision repeat on the same stream (ccav_ros.conversions)
