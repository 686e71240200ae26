# CCAV node parameters, in the standard ROS 2 parameter-file format: the same file works with
# `--ros-args --params-file` on a full ROS install. Nodes live in the /ccav namespace.
/**:
  ros__parameters:
    scenario: ""                          # scenario YAML; "" = the packaged default (Manhattan)
