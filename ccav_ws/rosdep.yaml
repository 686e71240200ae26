# rosdep keys that ros/rosdistro (rosdep/python.yaml) lacks, used by the package.xml files.
# Register: echo "yaml file://$PWD/ccav_ws/rosdep.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-ccav.list
# && rosdep update. (Versions are pinned in requirements.lock.)
python3-mcap-pip:
  debian: {pip: {packages: [mcap]}}
  ubuntu: {pip: {packages: [mcap]}}
python3-mcap-ros2-support-pip:
  debian: {pip: {packages: [mcap-ros2-support]}}
  ubuntu: {pip: {packages: [mcap-ros2-support]}}
python3-sumolib-pip:
  debian: {pip: {packages: [sumolib]}}
  ubuntu: {pip: {packages: [sumolib]}}
python3-eclipse-sumo-pip:
  debian: {pip: {packages: [eclipse-sumo]}}
  ubuntu: {pip: {packages: [eclipse-sumo]}}
python3-libsumo-pip:
  debian: {pip: {packages: [libsumo]}}
  ubuntu: {pip: {packages: [libsumo]}}
python3-traci-pip:
  debian: {pip: {packages: [traci]}}
  ubuntu: {pip: {packages: [traci]}}
python3-dask-distributed-pip:
  debian: {pip: {packages: [dask, distributed]}}
  ubuntu: {pip: {packages: [dask, distributed]}}
python3-foxglove-sdk-pip:
  debian: {pip: {packages: [foxglove-sdk]}}
  ubuntu: {pip: {packages: [foxglove-sdk]}}
