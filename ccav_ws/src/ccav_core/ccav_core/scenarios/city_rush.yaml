# Rush hour in the packaged city (city.yaml): 150 AVs leave the west end together for the east
# end, so capacity-blind routing sends them through the same cells at once, beyond their N.
# `ccav demo --scenario city_rush [--sim sumo] [--capacity-blind]` (docs/capacity.md).
name: city_rush
seed: 1

network:
  kind: sumo
  path: city.net.xml             # relative to this file
  vclass: passenger

base_stations:
  antennas: 128
  placement: explicit
  sites_file: city_sites.csv     # x_m,y_m,name in the network's frame
  snap_to_intersection: true
  # one carrier for the four sites (every BS interferes): with three channels, as on the
  # Manhattan lattice (channels: [0, 1, 2, 0]), 100 % of this small area's roads lie in the
  # 55 Mbit/s cells and communication-constrained routing has nothing to avoid; on one
  # channel 80.9 % do (speed-limit ESM)
  channel_reuse: 1

radio:                           # the Manhattan scenario's radio (ccav_core/model/radio.py)
  carrier_frequency_hz: 2.0e9
  bandwidth_hz: 20.0e6
  tx_power_dbm: 46.0
  users_per_bs: 6
  noise_figure_db: 9.0
  bs_height_m: 25.0
  ms_height_m: 1.5
  csi_delay_s: 1.0e-3
  los_half_width_m: 10.0
  shadowing_scale: 1.0
  shadowing_decorrelation_m: 50.0
  shadowing_grid_m: 10.0
  hardening_scale: 1.0
  measurement_noise_std: 0.02

gamma_levels_mbps: [40.0, 55.0, 70.0]
gamma_mbps: 55.0
epsilon: 0.05
bin_length_m: 10.0
speed_classes_mps: [5.0, 10.0, 15.0]   # urban streets: 50 km/h (13.89 m/s) and living streets (2.78 m/s)
min_samples: 10                  # reports per bin, BS and speed class before a bin is known (= survey passes)

esm:
  kind: speed_limit              # each segment's posted limit (the live ESM comes from the controllers)

# The trips of a demo on this scenario (ccav_core.model.demand); --trips overrides the count.
demand:
  algorithms: [two_layer]
  trips_per_algorithm: 150
  max_concurrent_trips: 150
  origins: {center_m: [1000.0, 800.0], radius_m: 250.0}
  goals: {center_m: [1740.0, 800.0], radius_m: 250.0}
