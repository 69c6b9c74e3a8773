# Sourced by the ROS 2 scripts (setup.sh, build_ros2.sh, ros2_env.sh): which ROS 2 distribution, and its
# requirements file, venv and workspace. ROS2_DISTRO=jazzy (the default: the LTS most ROS 2 users run) or
# kilted; ROS2_VENV and ROS2_WS override the folders. $root must be set.
ROS2_DISTROS=(jazzy kilted)
ROS2_DISTRO=${ROS2_DISTRO:-jazzy}
case " ${ROS2_DISTROS[*]} " in
  *" $ROS2_DISTRO "*) ;;
  *) echo "ROS2_DISTRO must be one of: ${ROS2_DISTROS[*]} (not '$ROS2_DISTRO')" >&2; exit 2 ;;
esac
ros2_requirements=$root/requirements-ros2-$ROS2_DISTRO.txt
venv2=${ROS2_VENV:-$root/.venv-ros2-$ROS2_DISTRO}
ws2=${ROS2_WS:-$root/.ws-ros2-$ROS2_DISTRO}
