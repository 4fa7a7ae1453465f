"""scripts/yade-ext-batch: yade-batch with the plugin, its job logs kept in an output folder, and a non-zero exit when
a job failed (yade-batch itself exits 0)."""
import os
import subprocess

from conftest import ROOT

JOB = os.path.join(ROOT, 'tests', 'yade', 'batch_job.py')


def _batch(cwd, table, *extra, env=None):
    return subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext-batch'), '-j', '2'] + list(extra) + [table, JOB],
                          capture_output=True, text=True, timeout=180, cwd=str(cwd), stdin=subprocess.DEVNULL,
                          env=dict(os.environ, **(env or {})))


def test_an_unquoted_string_fails_its_job_and_the_batch(tmp_path):
    (tmp_path / 'methods.table').write_text("method\n'mostRight'\nsmallestDeviation\n")  # the second is not quoted
    r = _batch(tmp_path, 'methods.table')
    assert r.returncode == 1, r.stdout + r.stderr
    logs = tmp_path / 'out' / 'batch' / 'methods'
    assert sorted(p.name for p in logs.iterdir()) == ['method=mostRight.log', 'method=smallestDeviation.log']
    assert 'Error' in (logs / 'method=smallestDeviation.log').read_text()
    assert str(os.path.join('out', 'batch', 'methods')) in r.stderr.strip().splitlines()[-1]  # where the logs are
    assert (tmp_path / 'result-mostRight.txt').exists() and not list(tmp_path.glob('*.log'))  # no log beside the table


def test_a_batch_whose_jobs_all_succeed_exits_0_with_its_logs_where_asked(tmp_path):
    (tmp_path / 'methods.table').write_text("method\n'mostRight'\n'smallestDeviation'\n")
    r = _batch(tmp_path, 'methods.table', env={'YADE_EXT_BATCH_LOGS': str(tmp_path / 'logs')})
    assert r.returncode == 0, r.stdout + r.stderr
    assert len(list((tmp_path / 'logs').glob('*.log'))) == 2 and not (tmp_path / 'out').exists()
