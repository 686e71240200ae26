import pathlib

from catkin_pkg.package import parse_package
from setuptools import find_packages, setup

# name, version, maintainers, description, licence: package.xml is the one source
PACKAGE_XML = parse_package(str(pathlib.Path(__file__).resolve().parent))

PACKAGE = PACKAGE_XML.name

setup(
    name=PACKAGE,
    version=PACKAGE_XML.version,
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        (
            "share/" + PACKAGE + "/config",
            ["config/ccav.params.yaml", "config/recorder_fastdds.xml", "config/nodes_fastdds.xml"],
        ),
    ],
    include_package_data=True,
    zip_safe=True,
    maintainer=", ".join(m.name for m in PACKAGE_XML.maintainers),
    maintainer_email=PACKAGE_XML.maintainers[0].email,
    description=PACKAGE_XML.description,
    license=", ".join(PACKAGE_XML.licenses),
    entry_points={
        "console_scripts": [
            "ccav = ccav_bringup.cli:main",
            "recorder_node = ccav_bringup.recorder_node:main",
            "component_container = ccav_bringup.container:main",
            "view_node = ccav_bringup.view_node:main",
            "foxglove_node = ccav_bringup.foxglove_node:main",
        ]
    },
)
