# A small grid (6 avenues x 12 streets, 1.25 km x 1.1 km, 3 BSs) where a cell shrinks while AVs
# drive through it: quick to run, and every AV's reports cover all 3 BSs (the fleet's default
# bs_per_report is 4), so its reports can erase any bin of the shrunken cell.
name: grid_shrink
seed: 1                          # shadowing field; random BS placement and ESM derive from it

network:
  kind: grid                     # grid | sumo
  avenues: 6                    # A, north-south lines block_length_m apart
  streets: 12                   # S, east-west lines block_width_m apart
  block_length_m: 250.0          # L
  block_width_m: 100.0           # W
  lanes: 2                       # per direction
  speed_limit_mps: 30.0
  two_way: true                  # the paper assumes two-way streets and avenues
  # kind: sumo
  # path: city.net.xml           # relative to this file
  # vclass: passenger            # keep edges this SUMO vehicle class may use

base_stations:
  count: 3                      # K
  antennas: 128                  # N_t
  placement: lattice             # lattice (uniform) | random | explicit
  snap_to_intersection: true
  channels: [0, 1, 0]           # BS 1 on a channel of its own: its power change alters no
                                 # other BS's interference
  # positions_m: [[500.0, 400.0], [1250.0, 1100.0]]   # placement: explicit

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
# The paper's cell rule: only BS 1's own region is its cell, so the shrink forces re-routes. Under
# the default "coverage" rule the other two BSs' covered islands can keep the routes covered (in
# one run of tests/test_shrink_run.py no route had to change: the tracker re-routes only a route
# that leaves every cell).
cell_rule: paper

esm:
  kind: random                   # constant | per_segment | random | speed_limit
  speeds_mps: [10.0, 20.0, 30.0] # random: choices (the paper's); per_segment: one per RS
  # speed_mps: 20.0              # constant
  # seed: 1                      # random; defaults to the scenario seed

# Scripted radio events (ccav_core.model.scenario): at t_s simulated seconds after the fleet's
# trips begin, BS `bs` (index in the BS list) changes its transmit power by tx_power_change_db.
# BS 1, at (1000, 300) m, drops 35 dB 10 s into the trips: by the radio model's cells at the
# scenario's ESM its own 55 Mbit/s cell shrinks from 25.0 to 3.3 km of road, and 9.6 of the
# 37.6 km covered leave every cell. The AVs' reports from then on erase the lost part from the
# rate map's cells, and the router re-routes the tracked trips whose remaining route crosses it
# (`ccav demo --scenario grid_shrink --sim-rate 5`).
# Live, the AVs drive at the controllers' v* (11.2 m/s), between the speed classes 10 and 20: the
# rate map judges their segments at 20 m/s (BS 1's model cell there: 25.6 -> 3.3 km), its
# estimate capped by the 10 m/s class, where the AVs' reports count (ccav_core.cells.
# speed_classes). That cap is what lets their reports erase the lost bins: the 20 m/s class holds
# only the survey's reports from before the drop.
events:
  - {t_s: 10.0, bs: 1, tx_power_change_db: -35.0}
