"""Which interpreter runs FreeCAD's geometry here, and a supervisor that says why it died.

FreeCAD 1.0 on Debian 13 (Python 3.13) crashes in `Part.makeCompound` when FreeCAD is
imported into a plain `python3`, while the same call works inside `freecadcmd`. So whether
the plain interpreter is safe is found out by a probe in a subprocess (once per interpreter
and FreeCAD build, cached), never by version numbers. Where it is not safe, the work runs in
`freecadcmd -c BOOT`, with this interpreter's `sys.path`, `sys.argv` and `sys.executable`
carried over, and its worker processes are `freecadcmd` too (`worker_executable`).

`python -m UrbanWB generate|variants` always runs its work in a child process watched by
the one that was started (`supervise`): if FreeCAD itself crashes, which no Python handler
sees, the parent still ends with an `error:` line naming the building being built. The
child leaves that building in a trail file (`trail`), and marks there that it printed its
own `error:` line.

    python -m UrbanWB.interpreter -m pytest -q tests     # a module, where FreeCAD is safe
    python -m UrbanWB.interpreter script.py ARGS          # a script, the same way

`URBANWB_FREECAD_HOST=python|freecadcmd` overrides the probe (the tests run both ways).
"""

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile

HOST_ENV = "URBANWB_FREECAD_HOST"  # python | freecadcmd | (unset: the probe decides)
BOOT_ENV = "URBANWB_BOOT"  # the state handed to freecadcmd's interpreter
INSIDE_ENV = "URBANWB_IN_FREECADCMD"  # set inside: the freecadcmd that runs us
TRAIL_ENV = "URBANWB_TRAIL"  # the supervisor's trail file
CHILD_ENV = "URBANWB_SUPERVISED"
FAULT_ENV = "URBANWB_FAULT_SEGV_AT"  # fault injection: SIGSEGV when the trail reaches this

# What the probe runs: the calls that crash a plain python3 on FreeCAD 1.0 / Python 3.13,
# and a document recompute, the rest of what a build does.
PROBE = (
    "import FreeCAD, Part\n"
    "b = Part.makeBox(1, 1, 1)\n"
    "c = Part.makeCompound([b, Part.makeBox(1, 1, 1, FreeCAD.Vector(2, 0, 0))])\n"
    "d = FreeCAD.newDocument('probe'); o = d.addObject('Part::Feature', 'P'); o.Shape = c\n"
    "d.recompute(); assert abs(o.Shape.Volume - 2) < 1e-9\n"
    "print('URBANWB-PROBE-OK')\n"
)

# Run inside `freecadcmd -c`: FreeCAD 1.0 exits without flushing Python's buffers, and
# treats any argument after -c as its own option, so everything comes through the env.
# freecadcmd's console sequencer writes "Recompute... (0 %) (1 %) ..." on file descriptor
# 1 at every recompute: Python's stdout keeps the real stdout, fd 1 goes to /dev/null.
BOOT = (
    "import json, os, runpy, sys\n"
    "sys.stdout.flush()\n"
    "sys.stdout = open(os.dup(1), 'w', buffering=1, encoding='utf-8', errors='replace')\n"
    "os.dup2(os.open(os.devnull, os.O_WRONLY), 1)\n"
    "s = json.loads(os.environ.pop(%r))\n"
    "sys.path[:0] = [p for p in s['path'] if p not in sys.path]\n"
    "sys.argv = s['argv']\n"
    "sys.executable = s['executable']\n"
    "os.environ[%r] = s['freecadcmd']\n"
    "rc = 0\n"
    "try:\n"
    "    if s['module']:\n"
    "        runpy.run_module(s['module'], run_name='__main__', alter_sys=True)\n"
    "    else:\n"
    "        runpy.run_path(s['argv'][0], run_name='__main__')\n"
    "except SystemExit as e:\n"
    "    rc = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)\n"
    "    if not isinstance(e.code, (int, type(None))):\n"
    "        print(e.code, file=sys.stderr)\n"
    "except BaseException:\n"
    "    import traceback; traceback.print_exc(); rc = 1\n"
    "finally:\n"
    "    sys.stdout.flush(); sys.stderr.flush()\n"
    "os._exit(rc)\n"
) % (BOOT_ENV, INSIDE_ENV)


def inside_freecadcmd():
    """Whether this process is our own `freecadcmd` (started by `run_in_freecadcmd`)."""
    return bool(os.environ.get(INSIDE_ENV))


def is_python(executable):
    """Whether `executable` is a Python interpreter (not FreeCAD's own program)."""
    return os.path.basename(executable or "").lower().startswith("python")


def freecadcmd():
    """FreeCAD's console program: $URBANWB_FREECADCMD, beside the running FreeCAD, or PATH."""
    if os.environ.get("URBANWB_FREECADCMD"):
        return os.environ["URBANWB_FREECADCMD"]
    if sys.executable and not is_python(sys.executable):  # the FreeCAD application itself
        here = os.path.dirname(os.path.realpath(sys.executable))
        for name in ("freecadcmd", "FreeCADCmd"):
            if os.access(os.path.join(here, name), os.X_OK):
                return os.path.join(here, name)
    for name in ("freecadcmd", "FreeCADCmd", "freecadcmd-daily"):
        found = shutil.which(name)
        if found:
            return found
    return None


def _freecad_module_file():
    import importlib.util

    # not deps.add_dependency_paths(): it imports FreeCAD, which the supervisor never needs
    spec = importlib.util.find_spec("FreeCAD")
    if spec is None or not spec.origin:
        return None
    if os.path.isfile(spec.origin):
        return spec.origin
    # inside freecadcmd FreeCAD is built in: the library a plain Python would load
    for folder in sys.path:
        for name in ("FreeCAD.so", "FreeCAD.pyd"):
            if folder and os.path.isfile(os.path.join(folder, name)):
                return os.path.join(folder, name)
    return spec.origin


def _cache_file(key):
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    digest = hashlib.sha1(key.encode()).hexdigest()[:16]
    return os.path.join(base, "urbanwb", f"probe-{digest}.json")


def plain_python_is_safe():
    """Whether FreeCAD's geometry works when imported into this interpreter (True/False), or
    None if FreeCAD is not importable here at all. Probed in a subprocess, cached."""
    forced = os.environ.get(HOST_ENV)
    if forced in ("python", "freecadcmd"):
        return forced == "python"
    module = _freecad_module_file()
    if module is None:
        return None
    stamp = os.stat(module).st_mtime_ns if os.path.isfile(module) else 0
    key = json.dumps([os.path.realpath(sys.executable), sys.version, module, stamp])
    cache = _cache_file(key)
    try:
        with open(cache) as f:
            return json.load(f)["safe"]
    except (OSError, ValueError, KeyError):
        pass
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    try:
        r = subprocess.run(
            [sys.executable, "-c", PROBE],
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
            cwd=tempfile.gettempdir(),
        )
        safe = r.returncode == 0 and "URBANWB-PROBE-OK" in r.stdout
        detail = f"status {r.returncode}"
    except subprocess.TimeoutExpired:
        safe, detail = False, "timed out"
    try:
        os.makedirs(os.path.dirname(cache), exist_ok=True)
        with open(cache, "w") as f:
            json.dump({"safe": safe, "probe": detail, "key": json.loads(key)}, f)
    except OSError:
        pass  # a read-only home: probe again next time
    return safe


def boot_command(argv, module, fcmd):
    """The freecadcmd command line and environment that run `module` (or the script
    argv[0]) with `argv` as this interpreter would."""
    state = {
        "path": [p for p in sys.path if p],
        "argv": list(argv),
        "executable": sys.executable,
        "module": module,
        "freecadcmd": fcmd,
    }
    env = dict(os.environ, **{BOOT_ENV: json.dumps(state)})
    return [fcmd, "-c", BOOT], env


def worker_executable():
    """The program multiprocessing should spawn for FreeCAD workers: None (this Python) in
    a plain interpreter, or a wrapper that runs Python's `-c PROG` in freecadcmd: inside our
    freecadcmd, and in the FreeCAD application or a user's FreeCADCmd, whose program is no
    Python (the GUI's import builds in such workers while its window stays live)."""
    if not inside_freecadcmd() and is_python(sys.executable):
        return None
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "scale", "freecadcmd-python")


def spawn_context():
    """multiprocessing's spawn context, with workers that can run FreeCAD here."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    exe = worker_executable()
    if exe is not None:
        if not inside_freecadcmd():  # the wrapper's freecadcmd: the one beside this FreeCAD
            os.environ.setdefault("URBANWB_FREECADCMD", freecadcmd() or "freecadcmd")
        ctx.set_executable(exe)
    return ctx


# -- the supervisor -------------------------------------------------------------------------

_trail_fd = None


def fault_point(text):
    """Fault injection for the tests: SIGSEGV, as a crash in OCC would, when `text` (say
    "building way/1") is $URBANWB_FAULT_SEGV_AT."""
    if text == os.environ.get(FAULT_ENV):
        os.kill(os.getpid(), signal.SIGSEGV)


def trail(text):
    """Leave `text` ("building ID", "error printed") for the supervisor, if there is one."""
    global _trail_fd
    path = os.environ.get(TRAIL_ENV)
    if path:
        try:
            if _trail_fd is None:
                _trail_fd = os.open(path, os.O_WRONLY | os.O_CREAT, 0o600)
            data = text.encode("utf-8", "replace")[:4000]
            os.ftruncate(_trail_fd, 0)
            os.pwrite(_trail_fd, data, 0)
        except OSError:
            pass
    fault_point(text)


def _describe(rc):
    if rc < 0:
        try:
            return f"was killed by {signal.Signals(-rc).name}"
        except ValueError:
            return f"was killed by signal {-rc}"
    return f"ended with status {rc} and no message"


def supervise(argv, module="UrbanWB"):
    """Run `python -m module argv` in a child (plain Python where FreeCAD is safe, else
    freecadcmd); its stdout and stderr are this process's. Returns the exit status, after an
    `error:` line of its own if the child died without one."""
    safe = plain_python_is_safe()
    fcmd = freecadcmd()
    fd, path = tempfile.mkstemp(prefix="urbanwb-trail-")
    os.close(fd)
    try:
        env = dict(os.environ, **{TRAIL_ENV: path, CHILD_ENV: "1"})
        if safe is False and fcmd:
            cmd, env2 = boot_command([module] + list(argv), module, fcmd)
            env.update(env2)
            env[TRAIL_ENV], env[CHILD_ENV] = path, "1"
            host = f"FreeCAD ({os.path.basename(fcmd)})"
        else:
            cmd = [sys.executable, "-m", module] + list(argv)
            host = "FreeCAD (in Python)"
        try:
            rc = subprocess.call(cmd, env=env)
        except KeyboardInterrupt:
            print("\nerror: interrupted", file=sys.stderr)
            return 1
        if rc == 0:
            return 0
        with open(path, encoding="utf-8", errors="replace") as f:
            left = f.read().strip()
        if left == "error printed":
            return rc
        where = f" while building {left[9:]}" if left.startswith("building ") else ""
        hint = (
            "; with --jobs 2 or more each building runs in a worker, and a crash is that "
            "building's `failed` entry"
            if where
            else ""
        )
        print(f"error: {host} {_describe(rc)}{where}{hint}", file=sys.stderr)
        return 1
    finally:
        os.unlink(path)


def run_in_freecadcmd(argv, module=None):
    """Run a module (or the script argv[0]) here if FreeCAD is safe in this interpreter,
    else in freecadcmd; return its exit status."""
    import runpy

    safe = plain_python_is_safe()
    fcmd = freecadcmd()
    if safe is False and fcmd and not inside_freecadcmd():
        cmd, env = boot_command(argv, module, fcmd)
        return subprocess.call(cmd, env=env)
    sys.argv = list(argv)
    try:
        if module:
            runpy.run_module(module, run_name="__main__", alter_sys=True)
        else:
            runpy.run_path(argv[0], run_name="__main__")
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    return 0


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    if argv[0] == "-m":
        if len(argv) < 2:
            print("error: -m needs a module name", file=sys.stderr)
            return 2
        return run_in_freecadcmd([argv[1]] + argv[2:], module=argv[1])
    return run_in_freecadcmd(argv)


if __name__ == "__main__":
    sys.exit(main())
