# One route request of a /ccav/get_routes batch: the fields of ccav_msgs/srv/GetRoute's request
# (tests/test_interfaces.py checks that they stay equal).

int64 NONE = -1

int64 start_intersection
geometry_msgs/Point start_position
int64 goal_intersection
geometry_msgs/Point goal_position
float64 gamma_mbps                # rate requirement; the router uses the cell map of the
                                  # smallest available gamma >= this value
string algorithm                  # "" or two_layer (default), two_layer_paper, shortest_time,
                                  # greedy, greedy_cc
bool allow_gamma_relaxation       # Remark 1: lower gamma step by step when no route exists
uint32 seed                       # for the randomised greedy baselines
uint32 max_top_layer_paths        # two_layer_paper enumeration bound; 0: the router's default
