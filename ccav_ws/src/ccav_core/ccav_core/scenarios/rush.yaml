# Rush hour on the default Manhattan scenario: 60 AVs leave the south end together for the
# north end, so capacity-blind routing sends them through the same cells at once, well beyond
# their N. `ccav demo --scenario rush [--sim sumo]` routes them capacity-aware (no BS above N,
# AVs held at their origin when needed); `--capacity-blind` routes them as the paper does, for
# the comparison (docs/capacity.md). Units are in the key names.
name: rush
seed: 1                          # shadowing field; random BS placement and ESM derive from it

network:
  kind: grid                     # grid | sumo | nav2 (a nav2_route GeoJSON graph)
  avenues: 11                    # A, north-south lines block_length_m apart
  streets: 51                    # S, east-west lines block_width_m apart
  block_length_m: 250.0          # L
  block_width_m: 100.0           # W
  lanes: 2                       # per direction
  speed_limit_mps: 30.0
  two_way: true                  # the paper assumes two-way streets and avenues
  # kind: sumo
  # path: city.net.xml           # relative to this file
  # vclass: passenger            # keep edges this SUMO vehicle class may use

base_stations:
  count: 21                      # K
  antennas: 128                  # N_t
  placement: lattice             # lattice (uniform) | random | explicit
  snap_to_intersection: true     # distinct RIs; two BSs snapped closer than half their sites' spacing are warned
  # positions_m: [[500.0, 400.0], [1250.0, 1100.0]]   # placement: explicit
  # max_road_distance_m: 500.0   # an explicit site farther from every road is refused (null: no check)
  # Frequency channels (ccav_core/model/channel_plan.py): only BSs on the serving BS's channel
  # interfere. Reuse 3 on the 3 x 7 lattice: no two neighbouring BSs share a channel, as the
  # paper has it ("adjacent cells often use different frequencies to avoid inter-cell
  # interference", Lemma 2), with the fewest channels that achieve it (3 x 20 MHz).
  # 1 = every BS on one channel (all interfere).
  channel_reuse: 3
  # channels: [0, 1, 2, ...]     # instead: one channel id per BS (any placement)

radio:                           # see ccav_core/model/radio.py for the model and its sources
  carrier_frequency_hz: 2.0e9
  bandwidth_hz: 20.0e6
  tx_power_dbm: 46.0
  users_per_bs: 6
  noise_figure_db: 9.0
  bs_height_m: 25.0
  ms_height_m: 1.5
  csi_delay_s: 1.0e-3            # tau, the LTE-A slot (paper, section III-B)
  los_half_width_m: 10.0
  shadowing_scale: 1.0
  shadowing_decorrelation_m: 50.0
  shadowing_grid_m: 10.0
  hardening_scale: 1.0
  measurement_noise_std: 0.02

gamma_levels_mbps: [40.0, 55.0, 70.0]
gamma_mbps: 55.0                 # the paper's main requirement
epsilon: 0.05
bin_length_m: 10.0
speed_classes_mps: [10.0, 20.0, 30.0]
min_samples: 10                  # reports per bin, BS and speed class before a bin is known (= survey passes)
cell_rule: coverage              # every covered region of a BS is a cell; paper: only the one holding the BS

esm:
  kind: random                   # constant | per_segment | random | speed_limit
  speeds_mps: [10.0, 20.0, 30.0] # random: choices (the paper's); per_segment: one per RS
  # speed_mps: 20.0              # constant
  # seed: 1                      # random; defaults to the scenario seed

# The trips of a demo on this scenario (ccav_core.model.demand); --trips overrides the count.
demand:
  algorithms: [two_layer]
  trips_per_algorithm: 60
  max_concurrent_trips: 60
  origins: {center_m: [1250.0, 300.0], radius_m: 600.0}
  goals: {center_m: [1250.0, 4700.0], radius_m: 600.0}
