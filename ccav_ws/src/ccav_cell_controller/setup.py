from setuptools import find_packages, setup

PACKAGE = "ccav_cell_controller"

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
    description="CCAV per-BS cell controller (Lemma 1) and channel allocator (Lemma 2) nodes; builds the effective speed map.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["cell_controller_node = ccav_cell_controller.cell_controller_node:main", "allocator_node = ccav_cell_controller.allocator_node:main"]},
)
