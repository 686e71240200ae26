# The requests of a /ccav/get_routes batch, as columns: request i is entry i of every column.
# The columns are GetRoute's request fields (tests/test_interfaces.py keeps them equal; a Point
# is its x and y columns). start_intersection, goal_intersection and gamma_mbps hold one entry
# per request (their length is the batch size); every other column holds one entry per request
# or none (then every request takes GetRoute's default for that field). Any other length refuses
# the batch whole (GetRoutes STATUS_INVALID_BATCH). The bounds (10,000 entries a column, 64 bytes a
# name) make the request type bounded: the router's DDS reader refuses a larger request before it
# is decoded (docs/security.md).

int64 NONE = -1

int64[<=10000] start_intersection         # NONE: use start_position_x/_y
float64[<=10000] start_position_x         # map frame [m]
float64[<=10000] start_position_y
int64[<=10000] goal_intersection          # NONE: use goal_position_x/_y
float64[<=10000] goal_position_x
float64[<=10000] goal_position_y
float64[<=10000] gamma_mbps               # rate requirement; the router uses the cell map of the
                                          # smallest available gamma >= this value
string<=64[<=10000] algorithm             # "" or two_layer (default), two_layer_paper, shortest_time,
                                          # greedy, greedy_cc
bool[<=10000] allow_gamma_relaxation      # Remark 1: lower gamma step by step when no route exists
uint32[<=10000] seed                      # for the randomised greedy baselines
uint32[<=10000] max_top_layer_paths       # two_layer_paper enumeration bound; 0: the router's default
bool[<=10000] best_effort                 # the best-effort route where no fully covered one exists
bool[<=10000] capacity_blind              # route as if alone (GetRoute.capacity_blind)
uint32[<=10000] pareto_routes             # k > 0: the Pareto front (GetRoutes.pareto_fronts), at most 16
