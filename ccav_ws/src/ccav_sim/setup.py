from setuptools import find_packages, setup

PACKAGE = "ccav_sim"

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
    description="CCAV simulated AV fleet.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["fleet_node = ccav_sim.fleet_node:main"]},
)
