# CCAV node parameters, in the standard ROS 2 parameter-file format: the same file works with
# `--ros-args --params-file` on a full ROS install. Nodes live in the /ccav namespace; the
# cell controllers in /ccav/bs_<id>. A node reads only the parameters it declares.
# GENERATED from ccav_ros/parameter_table.py (`ccav params --yaml`): edit the table, not this
# file (a test fails when they differ). Every parameter is listed at its default; those whose
# default is the scenario's (gamma_mbps, min_samples, carrier_frequency_hz) are left out, so
# the scenario file stays their one source, and so are those the launcher sets for each run
# (bs_id, checkpoint_path, output, report_subscribers, trip_journal_path). `ccav params` lists units, ranges and
# descriptions.

/**:
  ros__parameters:
    scenario: ""
    security: "off"
    keys_dir: ""

/ccav/ratemap:
  ros__parameters:
    signature_lifetime_s: 600.0             # s, [2, 86400]
    recompute_period_s: 1.0                 # s, [0.001, 3600]
    trim_senders: 0                         # senders, [0, 1000]
    sender_rate_per_s: 1000.0               # reports/s, [1e-06, 1000000000]
    sender_burst: 100000.0                  # reports, [1, 1000000000000]
    max_batch_reports: 100000               # reports, [1, 100000000]
    ingest_slice_reports: 10000             # reports, [1, 100000000]
    max_queued_reports: 2000000             # reports, [1, 1000000000]
    checkpoint_period_s: 5.0                # s, [0.01, 86400]

/ccav/router:
  ros__parameters:
    snap_tolerance_m: 50.0                  # m, [0, 1000000]
    max_top_layer_paths: 10000              # paths, [1, 10000000]
    max_batch_routes: 10000                 # requests, [1, 10000]
    max_batch_work_s: 10.0                  # s, [0, 86400]
    max_queued_calls: 1000                  # [1, 100000]
    anonymous_clients: false
    client_work_rate: 0.5                   # s/s, [0.001, 1000]
    client_work_burst_s: 10.0               # s, [0.001, 86400]
    reroute_min_saving_fraction: 0.1        # [0, 1]
    progress_timeout_s: 400.0               # s, sim time, [0.1, 1000000]
    capacity_aware: true
    capacity_fraction: 1.0                  # [0, 1]
    max_departure_delay_s: 300.0            # s, [0, 86400]
    departure_step_s: 10.0                  # s, [0.1, 3600]
    capacity_max_labels: 20000              # labels, [1, 100000000]
    booking_hold_s: 60.0                    # s, sim time, [0, 86400]
    booking_ttl_s: 60.0                     # s, sim time, [0.1, 86400]
    booking_margin_s: 2.0                   # s, sim time, [0, 600]
    booking_early_per_s: 0.0                # s/s, [0, 10]
    booking_late_per_s: 0.0                 # s/s, [0, 10]
    max_bookings: 20000                     # bookings, [1, 10000000]
    max_tracked_routes: 10000               # goals, [1, 1000000]
    track_goal_rate: 1.0                    # goals/s, [0.001, 1000]
    max_queued_goals: 1000                  # [1, 100000]
    track_goal_burst: 10.0                  # goals, [1, 100000]

/ccav/allocator:
  ros__parameters:
    signature_lifetime_s: 600.0             # s, [2, 86400]
    total_channels: 10.0                    # channels, [0, 1000000]
    objective: "max_total_throughput"
    granularity_channels: 0.0               # channels, [0, 1000000]
    solve_period_s: 1.0                     # s, [0.001, 3600]
    esm_rise_hold_s: 10.0                   # wall s, [0, 86400]
    esm_max_rise_hold_s: 3600.0             # wall s, [0, 86400]

/**/cell_controller:
  ros__parameters:
    signature_lifetime_s: 600.0             # s, [2, 86400]
    total_channels: 10.0                    # channels, [0, 1000000]
    publish_period_s: 1.0                   # s, [0.001, 3600]
    alpha: 2.0                              # [1, inf]
    t_pilot_s: 0.0005                       # s, [0, inf]
    t_slot_s: 0.0001                        # s, [0, inf]
    message_rate_hz: 50.0                   # Hz, [0, inf]
    t_message_s: 0.005                      # s, [0, inf]
    mimo_users: 10                          # AVs, [1, inf]
    lane_width_m: 3.0                       # m, [0, inf]
    min_headway_m: 0.0                      # m, [0, inf]
    speed_limit_mps: 30.0                   # m/s, [0, inf]

/ccav/fleet:
  ros__parameters:
    signature_lifetime_s: 600.0             # s, [2, 86400]
    algorithms: [two_layer, shortest_time, greedy, greedy_cc]
    trips_per_algorithm: 25                 # trips, [0, 1000000]
    max_concurrent_trips: 50                # trips, [1, 1000000]
    step_s: 1.0                             # s, [0.001, 60]
    sim_rate: 100.0                         # [0.001, 1000000]
    route_timeout_s: 30.0                   # s, [0.001, 3600]
    max_route_retries: 8                    # requests, [0, 1000]
    route_retry_s: 0.5                      # wall s, [0, 3600]
    route_retry_max_s: 8.0                  # wall s, [0, 3600]
    settle_s: 3.0                           # wall s, [0, 3600]
    convergence_timeout_s: 120.0            # wall s, [0, 86400]
    track_routes: true
    track_goal_timeout_s: 5.0               # wall s, [0.001, 3600]
    capacity_blind: false
    max_capacity_retries: 10                # requests, [0, 1000]
    capacity_retry_s: 60.0                  # s, sim time, [0, 86400]
    exit_when_done: true
    seed: 7                                 # [0, 4294967295]
    bs_per_report: 4                        # BSs, [1, 1000]
    gps_noise_m: 0.0                        # m, [0, 10000]
    sumo_gui: false
    sumo_cache_dir: ""
    sumo_background_period_s: 2.0           # s, [0, 3600]
    sumo_background_end_s: 7200.0           # SUMO s, [0, 1000000]
    sumo_warmup_s: 120.0                    # s, [0, 100000]
    sumo_time_to_teleport_s: 300.0          # s, [-1, 1000000]

/ccav/recorder:
  ros__parameters:
    output_dir: "bags"
    topic_prefix: "/ccav"
    extra_topics: [/diagnostics, /clock]
    discovery_period_s: 0.25                # s, [0.001, 3600]
    flush_period_s: 1.0                     # s, [0.001, 3600]
    max_message_bytes: 67108864             # bytes, [1, 2147483647]
    max_service_event_bytes: 1048576        # bytes, [1, 2147483647]
    queue_depth: 5000                       # msgs, [1, 1000000]
    max_batch: 10000                        # msgs, [1, 1000000]

/ccav/view:
  ros__parameters:
    security: "off"
    keys_dir: ""
    host: "127.0.0.1"
    port: 8765                              # [0, 65535]
    max_viewers: 128                        # viewers, [1, 10000]
    publish_period_s: 0.25                  # s, [0.02, 60]

/ccav/foxglove_bridge:
  ros__parameters:
    security: "off"
    keys_dir: ""
    host: "127.0.0.1"
    port: 8766                              # [0, 65535]
    topic_prefix: "/ccav"
    extra_topics: [/diagnostics, /clock]
    discovery_period_s: 1.0                 # s, [0.01, 3600]
    drain_period_s: 0.05                    # s, [0.001, 60]
    queue_depth: 2000                       # msgs, [1, 1000000]
    max_batch: 10000                        # msgs, [1, 1000000]
    max_message_bytes: 16777216             # bytes, [1, 2147483647]
    message_backlog_size: 1024              # msgs, [1, 1000000]
