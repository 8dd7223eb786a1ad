"""Launch tread_node with config/tread.yaml; the file parameters can be overridden on the command line.

    ros2 launch tread_ros tread.launch.py robot:=/abs/robot.yaml store:=/abs/store terrain:=pvc
    ros2 launch tread_ros tread.launch.py params_file:=/abs/my_tread.yaml use_sim_time:=true
    ros2 launch tread_ros tread.launch.py namespace:=robot1 robot:=/abs/robot.yaml method:=baseline

doc/ros.md lists the parameters.
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

# String parameters a launch argument may override (all but the topics and frames, which ROS remaps); an
# empty argument keeps the params file's value. tests/runtime/TreadNodeTest.cpp checks the list against the
# node's declarations.
FILE_PARAMETERS = ['method', 'robot', 'sensor', 'calib', 'store', 'terrain', 'material_map', 'terrain_forest',
                   'level_forest', 'terrain_config', 'cloud_sensor', 'model', 'features_config',
                   'pipeline_config', 'runtime_config', 'baseline_config', 'map_dir']

# Values that launch_ros passes to the node unquoted and rcl's YAML parser then reads as booleans (PyYAML
# quotes yes/no/on/off/true/false when it writes them, but not these).
_READ_AS_BOOLEAN = {'y', 'Y', 'n', 'N'}


def _tread_node(context):
    overrides = {}
    for name in FILE_PARAMETERS:
        value = LaunchConfiguration(name).perform(context)
        if value in _READ_AS_BOOLEAN:
            raise RuntimeError(f'{name}:={value}: ROS 2 would read this value as a boolean, not the string the '
                               f'node needs (launch_ros writes it unquoted, ros2/launch_ros#410); set {name} '
                               f'quoted in a params file instead (doc/ros.md)')
        if value:
            overrides[name] = value
    # A bag played with `ros2 bag play BAG --clock` needs the node on the bag's clock.
    overrides['use_sim_time'] = LaunchConfiguration('use_sim_time').perform(context).lower() == 'true'
    params_file = LaunchConfiguration('params_file').perform(context)
    namespace = LaunchConfiguration('namespace').perform(context)
    return [Node(package='tread_ros', executable='tread_node', name='tread', namespace=namespace or None,
                 output='screen', parameters=[params_file, overrides])]


def generate_launch_description():
    share = get_package_share_directory('tread_ros')
    arguments = [
        DeclareLaunchArgument('params_file', default_value=os.path.join(share, 'config', 'tread.yaml'),
                              description='node parameters (config/tread.yaml)'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='use the /clock of a played bag'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the node (its topics are relative to it)'),
    ]
    arguments += [DeclareLaunchArgument(name, default_value='', description=f'overrides the {name} parameter')
                  for name in FILE_PARAMETERS]
    return LaunchDescription(arguments + [OpaqueFunction(function=_tread_node)])
