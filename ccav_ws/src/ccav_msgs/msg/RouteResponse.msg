# One answer of a /ccav/get_routes batch: the fields and status codes of ccav_msgs/srv/GetRoute's
# response (tests/test_interfaces.py checks that they stay equal).

uint8 STATUS_OK = 0
uint8 STATUS_NO_ROUTE = 1         # no CC-feasible route at any gamma allowed
uint8 STATUS_UNKNOWN_START = 2
uint8 STATUS_UNKNOWN_GOAL = 3
uint8 STATUS_OFF_NETWORK = 4      # a position farther than the snap tolerance from every intersection
uint8 STATUS_INVALID_GAMMA = 5    # NaN, infinite or non-positive
uint8 STATUS_GAMMA_UNAVAILABLE = 6  # above every available cell map
uint8 STATUS_UNKNOWN_ALGORITHM = 7
uint8 STATUS_NO_CELL_MAP = 8      # the router has not received a cell map yet
uint8 STATUS_INTERNAL_ERROR = 9
uint8 STATUS_UNREACHABLE = 10     # no trip at all from start to goal on the road network
                                  # (drivable segments, allowed turns), whatever gamma

uint8 status
string message                    # human-readable reason
string algorithm                  # the algorithm that answered
int64[] intersection_ids          # route, in order (one entry when start = goal)
int64[] segment_ids
nav_msgs/Path path                # frame_id "map"; pose positions along the route polyline
float64 trip_duration_s           # sum of length / effective speed
float64 length_m
float64 covered_fraction          # share of trip time inside the gamma-rate cells used
int32[] cell_sequence             # BS ids of the cells crossed, in order (two_layer*)
float64 gamma_used_mbps
float64 planning_time_s
uint32 top_layer_paths            # paths enumerated (two_layer_paper)
bool enumeration_truncated        # the bound cut the enumeration short
uint64 cell_map_revision
uint64 esm_revision
