# The requests of a /ccav/get_routes batch, as columns: request i is entry i of every column.
# The columns are GetRoute's request fields (tests/test_interfaces.py keeps them equal; a Point
# is its x and y columns). start_intersection, goal_intersection and gamma_mbps hold one entry
# per request (their length is the batch size); every other column holds one entry per request
# or none (then every request takes GetRoute's default for that field). Any other length refuses
# the batch whole (GetRoutes STATUS_INVALID_BATCH).

int64 NONE = -1

int64[] start_intersection        # NONE: use start_position_x/_y
float64[] start_position_x        # map frame [m]
float64[] start_position_y
int64[] goal_intersection         # NONE: use goal_position_x/_y
float64[] goal_position_x
float64[] goal_position_y
float64[] gamma_mbps              # rate requirement; the router uses the cell map of the
                                  # smallest available gamma >= this value
string[] algorithm                # "" or two_layer (default), two_layer_paper, shortest_time,
                                  # greedy, greedy_cc
bool[] allow_gamma_relaxation     # Remark 1: lower gamma step by step when no route exists
uint32[] seed                     # for the randomised greedy baselines
uint32[] max_top_layer_paths      # two_layer_paper enumeration bound; 0: the router's default
bool[] best_effort                # the best-effort route where no fully covered one exists
bool[] capacity_blind             # route as if alone (GetRoute.capacity_blind)
uint32[] pareto_routes            # k > 0: the Pareto front (GetRoutes.pareto_fronts), at most 16
