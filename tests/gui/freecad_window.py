"""Run a script in a real FreeCAD window under Xvfb, as the GUI tests do: the script writes
its findings as JSON, with "ok" once it ran to its end (else "error": its traceback)."""

import json
import subprocess


def run_in_window(script, env, result_file, timeout=900):
    """(the script's JSON, the finished process) after checking the script ran to its end."""
    r = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", str(script)],
        env=dict(env, QTWEBENGINE_CHROMIUM_FLAGS="--no-sandbox"),
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert result_file.exists(), r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(result_file.read_text())
    assert result["ok"], result.get("error")
    return result, r
