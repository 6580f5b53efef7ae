# For catkin_python_setup(): the Python package hf_visual_servo (src/hf_visual_servo) carries the compiled
# pybind11 module servo_core (built into the devel/install python path by CMakeLists.txt).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['hf_visual_servo'], package_dir={'': 'src'}))
