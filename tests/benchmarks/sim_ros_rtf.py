#!/usr/bin/env python3
"""Real-time factor of the hf_sim ROS node (sensor mode), free-running and in lockstep with a stand-in
stack that answers every /clock tick with a cmd_vel. Starts its own roscore on a random port and stops
everything it started. No /work/shared data is needed.

    tests/benchmarks/sim_ros_rtf.py [--seconds 20] [--mode sensor|rendered]
"""
import argparse
import os
import random
import signal
import subprocess
import sys
import time


def run(mode, lockstep, seconds, port):
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, OPENBLAS_NUM_THREADS='1')
    procs = []
    try:
        procs.append(subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True))
        time.sleep(3.0)
        subprocess.run(['rosparam', 'set', '/use_sim_time', 'true'], env=env, check=True)
        procs.append(subprocess.Popen(
            ['roslaunch', 'hf_bringup', 'hf_sim.launch', 'mode:=%s' % mode, 'lockstep:=%s' % str(lockstep).lower(),
             'real_time_factor:=0'], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True,
            cwd=os.path.join(os.environ.get('HF_ROOT', '.'), 'src', '99_bringup', 'hf_bringup', 'launch', 'include')))
        code = r'''
import rospy, time, sys
from rosgraph_msgs.msg import Clock
from geometry_msgs.msg import Twist
from diagnostic_msgs.msg import DiagnosticArray
rospy.init_node('rtf_probe', disable_signals=True)
pub = rospy.Publisher('cmd_vel', Twist, queue_size=5)
lock = %r
state = {'t': None}
def on_clock(m):
    if lock:
        pub.publish(Twist())
    state['t'] = m.clock.to_sec()
rospy.Subscriber('/clock', Clock, on_clock, queue_size=5)
diag = {}
rospy.Subscriber('diagnostics', DiagnosticArray, lambda m: diag.update({kv.key: kv.value for s in m.status for kv in s.values}))
deadline = time.time() + 60
while state['t'] is None and time.time() < deadline:
    time.sleep(0.05)
w0, s0 = time.time(), state['t']
time.sleep(%f)
w1, s1 = time.time(), state['t']
print('%%.2f %%.2f %%s' %% (s1 - s0, w1 - w0, diag.get('lockstep_timeouts', '?')))
''' % (lockstep, seconds)
        out = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True, text=True, timeout=seconds + 90)
        if out.returncode != 0:
            raise RuntimeError(out.stderr[-2000:])
        s, w, timeouts = out.stdout.split()
        return float(s), float(w), timeouts
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGINT)
                p.wait(timeout=15)
            except Exception:  # noqa: BLE001 - already gone / stuck: kill it
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seconds', type=float, default=20.0)
    ap.add_argument('--mode', default='sensor', choices=('sensor', 'rendered'))
    a = ap.parse_args(argv)
    port = random.randint(20000, 40000)
    print('hf_sim ROS node, mode %s (machine load %.2f)' % (a.mode, os.getloadavg()[0]))
    for lockstep in (False, True):
        s, w, to = run(a.mode, lockstep, a.seconds, port + (1 if lockstep else 0))
        print('%-28s: %.1f s simulated in %.1f s wall -> real-time factor %.1fx (lockstep timeouts: %s)'
              % ('lockstep, stand-in stack' if lockstep else 'free-running', s, w, s / w, to))
    return 0


if __name__ == '__main__':
    sys.exit(main())
