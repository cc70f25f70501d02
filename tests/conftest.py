import pytest

from helpers import actuopt_cli, actuopt_in_process


@pytest.fixture(params=["in process", pytest.param("subprocess", marks=pytest.mark.process)])
def run_cli(request, capsys):
    """``run_cli(*args, cwd=None) -> (exit status, stdout, stderr)``: the command line
    through ``actuopt.cli.main`` in this process, and (marked ``process``) as the
    ``python -m actuopt.cli`` subprocess a user starts."""
    if request.param == "in process":
        return lambda *args, cwd=None: actuopt_in_process(capsys, *args, cwd=cwd)

    def in_subprocess(*args, cwd=None):
        proc = actuopt_cli(*args, cwd=cwd)
        return proc.returncode, proc.stdout, proc.stderr

    return in_subprocess
