# CCAV node parameters, in the standard ROS 2 parameter-file format: the same file works with
# `--ros-args --params-file` on a full ROS install. Nodes live in the /ccav namespace; the
# cell controllers in /ccav/bs_<id>. A node reads only the parameters it declares.
# Scenario-level settings (gamma_mbps, min_samples, ...) come from the scenario file, their one
# source: the nodes' defaults are the scenario's (set min_samples here only to override it for the
# live graph alone). `ros2 param describe` shows each parameter's description, units, range and
# whether it is read-only (most are: read once at start-up).
/**:
  ros__parameters:
    scenario: ""                  # scenario YAML; "" = the packaged default (Manhattan, 21 BSs)
    security: "off"               # "on": signed maps, authenticated reports (ccav_ros.auth); ccav
                                  # launch / demo set "on" and keys_dir (keys made for the run)
    keys_dir: ""                  # ccav keys generate --out DIR
    total_channels: 10.0          # B_0 (allocator; controllers: the equal share until an allocation)

/ccav/ratemap:
  ros__parameters:
    # QoS of the report streams and cell maps is overridable (read at start-up), e.g.
    # qos_overrides./ccav/rate_reports.subscription.depth: 50000
    recompute_period_s: 1.0       # debounce: cells recomputed at most this often, after new data
    max_batch_reports: 100000     # larger RateReportArray messages are refused whole (counted)
    ingest_slice_reports: 10000   # reports ingested per step: one step holds the node < 100 ms (Manhattan)
    max_queued_reports: 2000000   # reports waiting for ingestion; beyond, messages are dropped (counted)
    # per-sender limits, applied to authenticated reports (security on): one vote per AV per
    # bin, BS and speed class, and a token bucket per AV (a Manhattan survey trace: 36,500)
    trim_senders: 0               # lowest votes left out of each bin's estimate (1: one lying AV
                                  # per bin cannot uncover it, at a cost in accuracy)
    sender_rate_per_s: 1000.0
    sender_burst: 100000.0
    checkpoint_period_s: 5.0      # estimator checkpoint (when checkpoint_path is set; ccav launch
                                  # sets <run state dir>/ratemap_estimator.ckpt): a crash loses at
                                  # most the reports of this last period

/ccav/router:
  ros__parameters:
    snap_tolerance_m: 50.0        # map positions farther than this from every RI are refused
    max_top_layer_paths: 10000    # two_layer_paper enumeration bound

/ccav/allocator:
  ros__parameters:
    objective: max_total_throughput   # or max_min_fairness
    granularity_channels: 0.0     # 0: continuous channels; 1.0: whole channels (MILP)
    solve_period_s: 1.0

/**/cell_controller:
  ros__parameters:
    publish_period_s: 1.0         # re-check (AV timeouts); published only on change
    alpha: 2.0                    # T_v = 1 / (alpha f_D(v))
    t_pilot_s: 0.0005
    t_slot_s: 0.0001
    message_rate_hz: 50.0         # lambda_m (lambda_m T_m = 0.25)
    t_message_s: 0.005            # T_m
    mimo_users: 10                # L
    lane_width_m: 3.0             # W
    min_headway_m: 0.0            # D(v); 0 = neglected (eq. flow)
    speed_limit_mps: 30.0         # v_l

/ccav/fleet:
  ros__parameters:
    algorithms: [two_layer, shortest_time, greedy, greedy_cc]
    trips_per_algorithm: 25
    max_concurrent_trips: 50
    step_s: 1.0                   # simulated seconds per tick
    sim_rate: 100.0               # simulated seconds per wall second
    bs_per_report: 4              # strongest BSs each AV measures per sample (LTE reports up to 8);
                                  # under channel reuse 3 a BS meets gamma where it is 3rd or 4th strongest
    gps_noise_m: 0.0
    settle_s: 3.0                 # the ESM must be unchanged this long (wall s) before trips start
    convergence_timeout_s: 120.0
    seed: 7
