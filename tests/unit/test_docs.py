"""The one parameter table in docs/interfaces.md must match the package documents it is collected from."""
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')


def test_interfaces_parameter_table_is_up_to_date():
    tool = os.path.join(ROOT, 'docs', 'tools', 'merge_param_tables.py')
    res = subprocess.run([sys.executable, tool, '--check'], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_every_package_documents_its_parameters():
    text = open(os.path.join(ROOT, 'docs', 'interfaces.md')).read()
    for pkg in ('hf_perception', 'hf_tracking', 'hf_following', 'hf_visual_servo', 'hf_obstacle_map',
                'hf_local_planner', 'hf_sim'):
        assert '**%s**' % pkg in text, pkg
