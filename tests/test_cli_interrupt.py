"""Ctrl-C stops a running build (issue 27): a real `fourarc print` sent SIGINT at several moments
exits 130, its OpenSCAD child is gone, and the previous scad and mesh sets are as they were."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fakes import fake_program

from fourarc import files as files_mod
from fourarc.cli import interruptible, main

#: Plays OpenSCAD: writes "mesh <scad>" to its -o file; on call number $HANG (1-based) it records its
#: pid in calls/hang.pid and sleeps instead, as a long render would.
FAKE = ('d="$(dirname "$0")/calls"; mkdir -p "$d"; n=$(ls "$d" | grep -c call); n=$((n + 1)); touch "$d/call$n"\n'
        'for a; do last=$a; done\nwhile [ $# -gt 1 ]; do [ "$1" = "-o" ] && o=$2; shift; done\n'
        'if [ "$n" = "${HANG:-0}" ]; then echo $$ > "$d/hang.pid"; exec sleep 120; fi\n'
        'printf "mesh %s" "$last" > "$o"\n')


def listing(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _start(tmp_path: Path, fake: Path, hang: int, ignored: bool) -> subprocess.Popen:
    """`fourarc print` of the design edited (same name, so the same folders) into tmp_path/b; ``ignored``: SIGINT inherited ignored, as a
    run put in the background (&) by a shell without job control gets it."""
    env = dict(os.environ, FOURARC_OPENSCAD=str(fake), HANG=str(hang))
    disposition = signal.SIG_IGN if ignored else signal.SIG_DFL
    cfg = tmp_path / "robot_joint_40.toml"
    cfg.write_text("fn = 48\n", encoding="utf-8")
    return subprocess.Popen([sys.executable, "-m", "fourarc.cli", "print", "--out", str(tmp_path / "b"), "--config", str(cfg)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, disposition))


def _catches_sigint(pid: int) -> bool:
    """True once the process has installed its own SIGINT handler (it is inside fourarc's main)."""
    status = Path(f"/proc/{pid}/status").read_text()
    caught = int(next(ln for ln in status.splitlines() if ln.startswith("SigCgt:")).split()[1], 16)
    return bool(caught & (1 << (signal.SIGINT - 1)))


def _wait_for(test, proc: subprocess.Popen, what: str, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while not test():
        assert proc.poll() is None, f"the run ended ({proc.returncode}) before {what}: {proc.stderr.read()}"
        assert time.monotonic() < end, f"no {what} after {timeout} s"
        time.sleep(0.02)


def _old_set(tmp_path: Path, monkeypatch) -> tuple[Path, dict, dict]:
    fake = fake_program(tmp_path, "openscad", FAKE)
    monkeypatch.setenv("FOURARC_OPENSCAD", str(fake))
    assert main(["print", "--out", str(tmp_path / "b")]) == 0
    for call in (tmp_path / "bin" / "calls").iterdir():
        call.unlink()
    scad, stl = tmp_path / "b" / "scad" / "robot_joint_40", tmp_path / "b" / "stl" / "robot_joint_40"
    return fake, listing(scad), listing(stl)


def _interrupt_at(tmp_path: Path, fake: Path, moment: str, ignored: bool) -> tuple[subprocess.CompletedProcess, bool]:
    """The interrupted run, and whether the OpenSCAD it had started still runs after it ended."""
    calls = tmp_path / "bin" / "calls"
    hang = int(moment.removeprefix("render ")) if moment.startswith("render") else 1  # else: hold the run there
    proc = _start(tmp_path, fake, hang, ignored)
    try:
        if moment == "design":  # in main, the design still being checked: no staging folder yet
            _wait_for(lambda: _catches_sigint(proc.pid), proc, "SIGINT handler")
        elif moment == "staged":  # the output folders locked and staged, before any render
            _wait_for(lambda: any((tmp_path / "b" / "stl").glob(".robot_joint_40.stage-*")), proc, "staging folder")
        else:
            _wait_for(lambda: (calls / "hang.pid").is_file() and (calls / "hang.pid").read_text().strip(), proc,
                      f"OpenSCAD call {hang}")
        os.kill(proc.pid, signal.SIGINT)  # the process alone: its OpenSCAD child must be killed by it
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
        pid = int((calls / "hang.pid").read_text()) if (calls / "hang.pid").is_file() else None
        child_alive = pid is not None and _alive(pid)
        if child_alive:
            os.kill(pid, signal.SIGKILL)  # the test's own clean-up
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err), child_alive


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(") ")[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"


def _check_interrupted(tmp_path: Path, interrupted: tuple, old_scad: dict, old_stl: dict) -> None:
    run, child_alive = interrupted
    assert not child_alive, "OpenSCAD still runs after the interrupt"
    assert run.returncode == 130, (run.returncode, run.stderr)
    assert run.stderr.strip().splitlines()[-1] == "fourarc: interrupted", run.stderr
    b = tmp_path / "b"
    assert listing(b / "scad" / "robot_joint_40") == old_scad and listing(b / "stl" / "robot_joint_40") == old_stl
    assert sorted(p.name for p in (b / "stl").iterdir()) == ["robot_joint_40"]  # no stage, no lock left
    assert sorted(p.name for p in (b / "scad").iterdir()) == ["robot_joint_40"]


@pytest.mark.slow
def test_sigint_stops_a_background_run_that_inherited_it_ignored(tmp_path, monkeypatch):
    fake, old_scad, old_stl = _old_set(tmp_path, monkeypatch)
    run = _interrupt_at(tmp_path, fake, "render 2", ignored=True)
    _check_interrupted(tmp_path, run, old_scad, old_stl)


@pytest.mark.slow
@pytest.mark.parametrize("moment", ["design", "staged", "render 1", "render 4", "render 7"])
def test_sigint_at_any_moment_exits_130_with_the_old_set(moment, tmp_path, monkeypatch):
    fake, old_scad, old_stl = _old_set(tmp_path, monkeypatch)
    run = _interrupt_at(tmp_path, fake, moment, ignored=moment in ("design", "render 7"))
    _check_interrupted(tmp_path, run, old_scad, old_stl)


def test_python_m_exits_with_main_s_status_after_an_interrupt_ended_a_string_exec(tmp_path):
    """CPython under ``-m`` dies by SIGINT at exit once a KeyboardInterrupt ended a string exec (dataclasses make
    their methods so: Ctrl-C during an import), whatever main() returned; fourarc's __main__ resets that. The
    slow tier's design moment saw -2 once in about ten runs under load; here the trip is made on purpose."""
    (tmp_path / "trip").mkdir()
    # main() as the interrupted run's: a KeyboardInterrupt ends its last string exec, and it returns its status
    (tmp_path / "trip" / "__main__.py").write_text(
        "import runpy\nimport fourarc.cli\nreal = fourarc.cli.main\n\n"
        "def main(argv=None):\n    status = real(argv)\n    try:\n        exec('raise KeyboardInterrupt')\n"
        "    except KeyboardInterrupt:\n        pass\n    return status\n\n"
        "fourarc.cli.main = main\nrunpy.run_module('fourarc.cli', run_name='__main__', alter_sys=True)\n",
        encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    run = subprocess.run([sys.executable, "-m", "trip", "params"], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert run.returncode == 0, (run.returncode, run.stderr[-500:])


def test_an_interrupt_during_the_swap_puts_every_old_folder_back(tmp_path, monkeypatch):
    """SIGINT arriving while the folders are being swapped in (signals held): the swap is undone first."""
    a, b = tmp_path / "a", tmp_path / "b"
    for folder, text in ((a, "old a"), (b, "old b")):
        folder.mkdir()
        (folder / "f.txt").write_text(text)
    real = files_mod._swap_in

    def swap_then_ctrl_c(stage, folder):
        moved = real(stage, folder)
        if folder.name == "a":
            os.kill(os.getpid(), signal.SIGINT)  # held off: it is pending until the swap ends
        return moved

    monkeypatch.setattr(files_mod, "_swap_in", swap_then_ctrl_c)
    # as a command runs it (cli.interruptible): a test run started in the background inherits SIGINT ignored
    with pytest.raises(KeyboardInterrupt), interruptible():
        with files_mod.replaced_folders({a: frozenset({"f.txt"}), b: frozenset({"f.txt"})}) as stages:
            for stage in stages:
                (stage / "f.txt").write_text("new")
    assert (a / "f.txt").read_text() == "old a" and (b / "f.txt").read_text() == "old b"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "b"]
