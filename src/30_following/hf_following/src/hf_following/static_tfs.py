"""Static transforms base_link -> sensor frames from hf_bringup/config/robot.yaml (real robot; the
simulator publishes its own). Camera frames are optical (z forward, x right, y down), as robot.yaml says:
its poses are of the sensor bodies and the publisher adds the optical rotation."""
import math

import numpy as np

OPTICAL = ('fisheye', 'rgbd')


def _quat_from_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def _qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def sensor_transforms(robot_cfg):
    """[(parent, child, (x, y, z), (qx, qy, qz, qw))] for every sensor of robot.yaml."""
    base = robot_cfg['robot']['base_frame']
    out = []
    for name, s in robot_cfg['sensors'].items():
        xyz = [float(v) for v in s['xyz']]
        rpy = [float(v) for v in s.get('rpy', [0, 0, 0])]
        if len(xyz) != 3 or len(rpy) != 3 or not all(map(math.isfinite, xyz + rpy)):
            raise ValueError('robot.yaml sensors/%s: xyz and rpy need 3 finite numbers' % name)
        q = _quat_from_rpy(*rpy)
        if name in OPTICAL:
            q = _qmul(q, _quat_from_rpy(-math.pi / 2, 0.0, -math.pi / 2))
        out.append((base, s['frame'], tuple(xyz), tuple(float(v) for v in np.array(q) / np.linalg.norm(q))))
    return out


def main():
    import rospy
    import tf2_ros
    import yaml
    from geometry_msgs.msg import TransformStamped
    rospy.init_node('sensor_static_tfs')
    path = rospy.get_param('~robot_yaml')
    try:
        with open(path) as f:
            tfs = sensor_transforms(yaml.safe_load(f))
    except (OSError, KeyError, ValueError, yaml.YAMLError) as err:
        rospy.logfatal('sensor_static_tfs: cannot use %s: %s', path, err)
        raise SystemExit(1)
    br = tf2_ros.StaticTransformBroadcaster()
    msgs = []
    for parent, child, xyz, q in tfs:
        m = TransformStamped()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id, m.child_frame_id = parent, child
        m.transform.translation.x, m.transform.translation.y, m.transform.translation.z = xyz
        (m.transform.rotation.x, m.transform.rotation.y, m.transform.rotation.z,
         m.transform.rotation.w) = q
        msgs.append(m)
        rospy.loginfo('static tf %s -> %s: %s', parent, child, xyz)
    br.sendTransform(msgs)
    rospy.spin()
