# Generated for catkin_python_setup(): the ROS-free core lives in src/hf_following.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['hf_following'], package_dir={'': 'src'}))
