# Model parameters of a cell's slotted TDD MIMO traffic control (paper, section IV-C).

float64 carrier_frequency_hz      # f_c
float64 alpha                     # pilot-rate scaling factor (> 1): T_v = 1 / (alpha f_D(v))
float64 t_pilot_s                 # uplink pilot length T_pilot
float64 t_slot_s                  # slot length T_slot
float64 message_rate_hz           # lambda_m
float64 t_message_s               # T_m (lambda_m T_m < 1)
int32 mimo_users                  # L: AVs served per downlink slot
float64 lane_width_m              # W
float64 min_headway_m             # D(v) (0: neglected, eq. flow)
float64 speed_limit_mps           # v_l
