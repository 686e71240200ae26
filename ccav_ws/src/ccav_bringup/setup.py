from setuptools import find_packages, setup

PACKAGE = "ccav_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", ["config/ccav.params.yaml"]),
    ],
    include_package_data=True,
    zip_safe=True,
    maintainer="CCAV team",
    maintainer_email="ccav-team@example.com",
    description="CCAV bring-up: launcher, component container, MCAP recorder, the ccav CLI, parameter files and scenarios.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["ccav = ccav_bringup.cli:main", "recorder_node = ccav_bringup.recorder_node:main", "component_container = ccav_bringup.container:main"]},
)
