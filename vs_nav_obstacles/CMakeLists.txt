cmake_minimum_required(VERSION 3.16)
project(vs_nav_obstacles)
find_package(catkin REQUIRED)
# No code yet: see README.md for what this package will hold.
catkin_package()
