"""evaluate.sh --ray: the same seeded trials as Ray tasks on a local cluster give the same results.json as the
multiprocessing run, Ray is stopped afterwards, and an address with no Ray head behind it is a message and exit
status 2 before any trial starts (docs/evaluation.md, 'Trials on a Ray cluster')."""
import json
import socket

import pytest

ray = pytest.importorskip('ray', reason='ray is installed by the full set-up (requirements-full.txt)')

from hf_evaluation import cli  # noqa: E402  (after the skip: the harness needs the full set-up)

# 4 seeded trials: 2 marker walks x (Ours, w/o re-id)
ARGS = ['--condition', 'markers', '--variants', 'ours,wo_reid', '--trials', '2', '--seed', '7', '--jobs', '2',
        '--no-plots']


def _results(out):
    with open(out / 'results.json') as f:
        return json.load(f)


def test_ray_local_gives_the_multiprocessing_results_and_stops(tmp_path):
    assert cli.main(ARGS + ['--out', str(tmp_path / 'mp')]) == 0
    assert cli.main(ARGS + ['--ray', 'local', '--out', str(tmp_path / 'ray')]) == 0
    mp_res, ray_res = _results(tmp_path / 'mp'), _results(tmp_path / 'ray')
    assert sorted(mp_res) == ['ours', 'wo_reid'] and all(r['markers']['trials'] == 2 for r in mp_res.values())
    assert ray_res == mp_res
    assert not ray.is_initialized()
    with open(tmp_path / 'ray' / 'trials.jsonl') as f:
        assert sorted((t['variant'], t['seed']) for t in map(json.loads, f)) == \
            sorted((v, 7000 + i) for v in ('ours', 'wo_reid') for i in range(2))


def _closed_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


@pytest.mark.parametrize('address,msg', [('127.0.0.1:%d' % _closed_port(), 'no Ray head reachable'),
                                         ('localhost:notaport', 'is not a number')])
def test_unreachable_or_malformed_address_is_a_message_and_exit_2(tmp_path, capsys, address, msg):
    with pytest.raises(SystemExit) as e:
        cli.main(ARGS + ['--ray', address, '--out', str(tmp_path)])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert msg in err and address in err
    assert not (tmp_path / 'trials.jsonl').exists()   # nothing ran
