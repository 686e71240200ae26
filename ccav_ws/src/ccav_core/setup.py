from setuptools import find_packages, setup

PACKAGE = "ccav_core"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    package_data={PACKAGE: ["scenarios/*.yaml", "scenarios/*.net.xml", "scenarios/*.csv", "scenarios/*.md"]},
    zip_safe=True,
    maintainer="CCAV team",
    maintainer_email="ccav-team@example.com",
    description="CCAV functional core: road networks, radio model, gamma-rate cells, routing, CCTC (Lemmas 1 and 2), metrics. Plain Python, no ROS imports.",
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
