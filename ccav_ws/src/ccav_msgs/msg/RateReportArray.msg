# A batch of rate reports in columnar form (one entry per report in every array), e.g. what a
# BS relays at once. All arrays must have the same length; a batch that does not is rejected
# whole. segment_ids[i] = RateReport.NO_SEGMENT and offsets_m[i] = NaN when unknown.

std_msgs/Header header            # frame_id: "map"
string[] av_ids
int32[] bs_ids
float64[] x_m
float64[] y_m
int64[] segment_ids
float64[] offsets_m
float64[] speeds_mps
float64[] rates_mbps
int64[] stamps_ns                 # measurement times, nanoseconds since the epoch of header.stamp
string key_id                     # the relaying BS, "bs_<id>", whose key signs the batch
uint64 sequence                   # per key_id, strictly increasing (replays are rejected)
uint8[] mac                       # HMAC-SHA256 with key_id's key over every field above
                                  # (ccav_core.auth.batch_bytes); empty when security is off
