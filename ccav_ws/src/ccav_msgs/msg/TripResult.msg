# A finished (or abandoned) trip of a simulated AV. Published on /ccav/trip_results.

std_msgs/Header header
string av_id
uint64 trip_id
string algorithm                  # two_layer, two_layer_paper, shortest_time, greedy, greedy_cc
int64 start_intersection
int64 goal_intersection
float64 gamma_mbps
bool route_found
float64 planned_duration_s        # from the route response
float64 trip_duration_s           # as driven
float64 length_m
float64 covered_fraction          # P_c: share of driving time with P(rate > gamma) >= 1 - epsilon
bool success                      # P_c = 100 %
int64[] segment_ids
uint32 reroutes                   # routes replaced while driving (/ccav/track_route re-routes taken)
float64 first_route_covered_fraction  # P_c had the AV kept its first route (NaN: no route)
bool tracked                      # its route was tracked over /ccav/track_route
float64 origin_wait_s             # held at the origin before departing (capacity-aware admission)
uint8[] reroute_reasons           # TrackRoute feedback REASON_* of each re-route taken, in order
uint64 signer_sequence            # rises with each result the fleet publishes, across restarts
builtin_interfaces/Time expires   # wall clock (ccav_core.trust.envelope)
string key_id                     # signing role: fleet
uint8[] signature                 # Ed25519 over the topic and the serialized message before these
                                  # 64 bytes (ccav_core.trust.envelope); empty when security is off
