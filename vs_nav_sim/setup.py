# catkin_python_setup: the vs_nav_sim Python module (world and scenario files, geometry, scoring, the monitor)
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["vs_nav_sim"], package_dir={"": "src"}))
