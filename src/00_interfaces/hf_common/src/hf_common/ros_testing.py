"""Helpers shared by the packages' rostests (ROS: imports rospy and geometry_msgs; not used at run time)."""
import rospy
from geometry_msgs.msg import TransformStamped


def optical_tf(child='fisheye_optical_frame', x=0.2, z=0.9, parent='base_link'):
    """The static transform parent -> a camera's optical frame at (x, 0, z) looking along the parent's x
    (optical: z forward, x right, y down; rpy = -pi/2, 0, -pi/2). Defaults: the fisheye of robot.yaml."""
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.z = x, z
    t.transform.rotation.x, t.transform.rotation.y = -0.5, 0.5
    t.transform.rotation.z, t.transform.rotation.w = -0.5, 0.5
    return t
