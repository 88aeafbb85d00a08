# catkin_python_setup: the vs_nav_common Python module (the reference folder's format, the goal client)
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["vs_nav_common"], package_dir={"": "src"}))
