# The answers of a /ccav/get_routes batch, as columns: answer i (to request i) is entry i of
# every per-route column. The columns are GetRoute's response fields and status codes
# (tests/test_interfaces.py keeps them equal). A variable-length field is one concatenated
# column plus <field>_offsets, N + 1 entries from 0: answer i's entries are
# field[offsets[i]:offsets[i + 1]]; the nav_msgs/Path is path_x/path_y with path_offsets.
# trip_duration_s, length_m, covered_fraction and gamma_used_mbps are NaN without a route.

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
uint8 STATUS_BEST_EFFORT = 19     # best_effort asked and no fully covered route: the route with
                                  # the least uncovered time (uncovered_stretches), fastest of those
uint8 STATUS_INVALID_PARETO_ROUTES = 20  # pareto_routes above 16
uint8 STATUS_NO_CAPACITY = 21     # capacity-aware: every route within the delay bound enters a full BS
uint8 STATUS_DEFERRED = 22        # the client's routing budget or the batch's work bound came
                                  # first: send it again (later)
uint8 STATUS_UNAUTHENTICATED = 18 # (GetRoute only: a batch without a valid signature is refused whole)

uint8[] status
string[] message                  # human-readable reason
string[] algorithm                # the algorithm that answered
int64[] intersection_ids          # every route's, in order (one entry when start = goal)
uint32[] intersection_ids_offsets
int64[] segment_ids
uint32[] segment_ids_offsets
float64[] path_x                  # map frame [m]: the points along each route polyline
float64[] path_y                  # (empty with omit_paths)
uint32[] path_offsets
float64[] trip_duration_s         # sum of length / effective speed
float64[] length_m
float64[] covered_fraction        # share of trip time inside the gamma-rate cells used
int32[] cell_sequence             # cell ids (GammaCell.cell_id) of the cells crossed, in order (two_layer*)
uint32[] cell_sequence_offsets
int32[] bs_sequence               # the BS of each cell of cell_sequence
uint32[] bs_sequence_offsets
float64[] gamma_used_mbps
float64[] planning_time_s
uint32[] top_layer_paths          # paths enumerated (two_layer_paper)
bool[] enumeration_truncated      # the bound cut the enumeration short
uint64[] cell_map_revision
uint64[] esm_revision
float64[] uncovered_s             # driving time outside every cell of the map (0 on CC routes)
float64[] departure_delay_s       # capacity-aware: wait at the origin before departing [s]
ccav_msgs/UncoveredStretch[] uncovered_stretches  # every answer's, in driving order
uint32[] uncovered_stretches_offsets
