"""hf_following is robot-side: it imports neither the simulator (hf_sim) nor the evaluation harness that drives it
(hf_evaluation), which the robot's set-up does not build."""
import ast
import importlib
import os
import pkgutil
import subprocess
import sys

import pytest

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FORBIDDEN = ('hf_sim', 'hf_evaluation')


def sources():
    for sub in ('src', 'nodes'):
        for dirpath, _, files in os.walk(os.path.join(PKG, sub)):
            for f in files:
                path = os.path.join(dirpath, f)
                if f.endswith('.py') or (sub == 'nodes' and open(path, 'rb').readline().startswith(b'#!')):
                    yield path


def imported(path):
    for node in ast.walk(ast.parse(open(path, 'rb').read(), path)):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split('.')[0], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split('.')[0], node.lineno


def test_no_source_imports_the_simulator():
    files = list(sources())
    assert len(files) >= 10, files          # the walk found the package's modules and nodes
    bad = ['%s:%d: import %s' % (os.path.relpath(p, PKG), line, mod)
           for p in files for mod, line in imported(p) if mod in FORBIDDEN]
    assert not bad, '\n'.join(bad)


def test_modules_import_with_the_simulator_blocked():
    """Every module that imports without ROS also imports when hf_sim and hf_evaluation cannot be imported
    (None in sys.modules makes `import hf_sim` raise ImportError), in a fresh interpreter."""
    pytest.importorskip('hf_following')
    import hf_following
    names = ['hf_following.' + m.name for m in pkgutil.iter_modules(hf_following.__path__)]
    assert 'hf_following.controller' in names
    code = ('import sys, importlib\n'
            'for m in %r: sys.modules[m] = None\n'
            'ok = []\n'
            'for n in %r:\n'
            '    try:\n'
            '        importlib.import_module(n)\n'
            '    except ImportError as e:\n'
            '        if any(f in str(e) for f in %r): raise\n'
            '        continue\n'
            '    ok.append(n)\n'
            'print(" ".join(ok))\n' % (FORBIDDEN, names, FORBIDDEN))
    res = subprocess.run([sys.executable, '-c', code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, check=False)
    assert res.returncode == 0, res.stderr
    assert 'hf_following.controller' in res.stdout.split(), res.stdout + res.stderr
    assert importlib.import_module('hf_following.variants').VARIANT_SWITCHES['ours']['use_reid']
