from setuptools import find_packages, setup

PACKAGE = "ccav_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    include_package_data=True,
    zip_safe=True,
    maintainer="CCAV team",
    maintainer_email="ccav-team@example.com",
    description="CCAV ROS shell helpers shared by the nodes: runtime guard (loopback discovery), signal handling, QoS profiles, message conversions.",
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
