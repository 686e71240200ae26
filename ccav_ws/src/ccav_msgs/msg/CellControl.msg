# What one BS's cell controller tells its AVs and the allocator (paper, section IV: Lemma 1).
# Published on /ccav/bs_<id>/cell_control (transient local, reliable), periodically and on change.

std_msgs/Header header
int32 bs_id
float64 optimal_speed_mps         # v*
int32 max_controllable_avs        # N_Gamma^{v*}(B)
float64 allocated_channels        # B
float64 cell_sum_flow_av_per_min  # F_m* (eq. flow)
int32 lanes                       # lanes into (= out of) the cell
float64 road_area_m2              # C: road surface covered by the cell
int32 active_avs                  # AVs currently controlled
int32 admission_remaining         # AVs the cell can still accept now
CctcParameters parameters
uint64 signer_sequence            # rises with each message its signer publishes, across restarts
builtin_interfaces/Time expires   # wall clock: refused after it (a replay); re-signed before it
string key_id                     # signing role (ccav_core.trust.identities.expected_signer)
uint8[] signature                 # Ed25519 over the topic and the serialized message before these
                                  # 64 bytes (ccav_core.trust.envelope); empty when security is off
