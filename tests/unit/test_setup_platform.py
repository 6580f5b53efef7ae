"""launch_scripts/setup.sh picks its install path from the platform: Debian 12 (full or --robot), an existing ROS
Noetic in /opt/ros/noetic (--robot only), anything else stops with a message naming both supported paths.
(HF_OS_RELEASE / HF_NOETIC_SETUP stand in for /etc/os-release and /opt/ros/noetic/setup.bash; HF_SETUP_CHECK_ONLY
stops after the platform check, before anything is installed.)"""
import os
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
SETUP = os.path.join(ROOT, 'launch_scripts', 'setup.sh')
DEBIAN12 = 'ID=debian\nVERSION_ID="12"\nPRETTY_NAME="Debian GNU/Linux 12 (bookworm)"\n'
FOCAL = 'ID=ubuntu\nVERSION_ID="20.04"\nPRETTY_NAME="Ubuntu 20.04.6 LTS"\n'
JAMMY = 'ID=ubuntu\nVERSION_ID="22.04"\nPRETTY_NAME="Ubuntu 22.04.4 LTS"\n'


def run(tmp_path, os_release, *args, noetic=False):
    rel = tmp_path / 'os-release'
    rel.write_text(os_release)
    setup_bash = tmp_path / 'noetic_setup.bash'
    if noetic:
        setup_bash.write_text('# stand-in\n')
    env = dict(os.environ, HF_OS_RELEASE=str(rel), HF_NOETIC_SETUP=str(setup_bash), HF_SETUP_CHECK_ONLY='1')
    res = subprocess.run(['bash', SETUP] + list(args), env=env, capture_output=True, text=True, timeout=30)
    return res.returncode, res.stdout + res.stderr


def test_debian12_full_and_robot(tmp_path):
    assert run(tmp_path, DEBIAN12) == (0, 'platform: debian12, mode: full\n')
    assert run(tmp_path, DEBIAN12, '--robot') == (0, 'platform: debian12, mode: robot\n')


def test_noetic_robot_only(tmp_path):
    assert run(tmp_path, FOCAL, '--robot', noetic=True) == (0, 'platform: noetic, mode: robot\n')
    rc, out = run(tmp_path, FOCAL, noetic=True)
    assert rc == 1 and "run 'setup.sh --robot'" in out


def test_other_os_names_both_supported_paths(tmp_path):
    for args in ((), ('--robot',)):
        rc, out = run(tmp_path, JAMMY, *args)
        assert rc == 1, out
        assert 'Ubuntu 22.04.4 LTS' in out and 'Debian 12' in out and '/opt/ros/noetic' in out and 'Python 3.8' in out


def test_unknown_option_is_exit_2(tmp_path):
    rc, out = run(tmp_path, DEBIAN12, '--robo')
    assert rc == 2 and "unknown option '--robo'" in out
