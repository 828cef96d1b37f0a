"""Run a script in a real FreeCAD window under Xvfb, as the GUI tests do: the script writes
its findings as JSON, with "ok" once it ran to its end (else "error": its traceback)."""

import json
import os
import signal
import subprocess


def run_in_window(script, env, result_file, timeout=900):
    """(the script's JSON, the finished process) after checking the script ran to its end.
    Past `timeout` the whole window goes (xvfb-run, Xvfb and FreeCAD: a FreeCAD left behind
    would go on eating the machine's memory under the next tests)."""
    proc = subprocess.Popen(
        ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", str(script)],
        env=dict(env, QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        raise AssertionError(f"{script} ran past {timeout} s: {(out + err)[-3000:]}") from None
    r = subprocess.CompletedProcess(proc.args, proc.returncode, out, err)
    assert result_file.exists(), r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(result_file.read_text())
    assert result["ok"], result.get("error")
    return result, r
