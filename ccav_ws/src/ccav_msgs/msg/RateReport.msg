# One downlink rate measurement made by an AV, with its GPS position (paper, section II-B).
# Published by AVs on /ccav/rate_reports; aggregated into gamma-rate cells by ccav_ratemap.

int64 NO_SEGMENT = -1

std_msgs/Header header            # stamp: measurement time; frame_id: "map"
string av_id
int32 bs_id                       # base station whose downlink was measured
geometry_msgs/Point position      # map frame, metres (z ignored)
int64 segment_id                  # road segment the AV was on, or NO_SEGMENT (then map-matched)
float64 offset_m                  # distance along segment_id from its start; NaN when unknown
float64 speed_mps                 # AV speed while measuring
float64 rate_mbps                 # measured downlink rate, Mbit/s
uint64 sequence                   # per av_id, strictly increasing (replays are rejected)
uint8[] mac                       # HMAC-SHA256 with av_id's key over every field above
                                  # (ccav_core.auth.report_bytes); empty when security is off
