# The Python package multi_robot_guidance (src/multi_robot_guidance/), for catkin_python_setup()
# in CMakeLists.txt: in the devel space catkin makes it importable together with the generated
# messages (multi_robot_guidance.msg, multi_robot_guidance.srv); `make install` installs it.
# Not meant to be run by hand (catkin calls it).
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["multi_robot_guidance"],
    package_dir={"": "src"},
    # the study server's page (study_server.py serves it from beside the module)
    package_data={"multi_robot_guidance": ["study_web/*"]},
))
