"""FreeCAD's own progress bar (status bar, Esc cancels) as an api `progress` callback.

FreeCAD's sequencer repaints the window only when it steps, and only while it runs does it
hold back the user's clicks and keys (a click into a half-built city must wait). A run in
workers calls back every pool.POLL_S whether or not a solid is done, so the window is kept
painted here, an Esc is answered at once, and after a cancel a second bar, which cannot be
cancelled, keeps the window painted and locked while the finished buildings are put in."""

import time

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

EVENTS_S = 0.05  # the longest the window goes without handling its events
SHOW_AFTER_S = 2.0  # the sequencer's own delay before it shows its bar


def _status_bar_widget():
    """The sequencer's progress bar in the status bar (there is one), or None."""
    mw = FreeCADGui.getMainWindow()
    bars = mw.statusBar().findChildren(QtGui.QProgressBar) if mw is not None else []
    return bars[0] if len(bars) == 1 else None


class _EscWatch(QtCore.QObject):
    """Notes an Esc key press, and lets it on to the sequencer's own filter (which marks the
    run for cancelling and asks "Abort the operation?" at its next step)."""

    pressed = False

    def eventFilter(self, obj, event):  # noqa: N802, ARG002 - Qt's event filter
        if event.type() == QtCore.QEvent.KeyPress and event.key() == QtCore.Qt.Key_Escape:
            self.pressed = True
        return False


def _aborted(e):
    # 0.20 raises RuntimeError("abort progress indicator"), 1.0 FreeCADAbort
    return isinstance(e, FreeCAD.Base.FreeCADAbort) or "abort" in str(e)


class ProgressBar:
    """progress(done, total) -> False once the user cancelled; the run keeps what is built."""

    def __init__(self, text):
        self.text = text
        self.cancelled = self.finished = False
        self.bar = self.esc = None
        self.shown = 0
        self.events_at = 0.0
        self.guarded = None

    def _start(self, text, total):
        self.total = total
        self.started_at = time.monotonic()
        self.bar = FreeCAD.Base.ProgressIndicator()
        self.bar.start(text, max(1, total))
        if not self.cancelled:
            self.esc = _EscWatch()
            QtGui.QApplication.instance().installEventFilter(self.esc)
        self.last_value = 0  # the highest value this run's bar has shown
        self.guarded = _status_bar_widget()
        if self.guarded is not None:
            self.guarded.valueChanged.connect(self._guard)

    def __call__(self, done, total):
        if self.finished:
            return not self.cancelled
        if self.bar is not None and total != self.total and not self.cancelled:
            self.stop()  # the run's size is known once its file is planned
            self.shown = 0
        if self.bar is None:
            self._start(self.text, total)
        try:
            if self.esc is not None and self.esc.pressed and self.shown < max(1, total):
                self.esc.pressed = False
                self.shown += 1
                self.bar.next(True)  # the sequencer asks; No goes on
            while self.shown < done:
                self.shown += 1
                self.bar.next(not self.cancelled)
        except (FreeCAD.Base.FreeCADAbort, RuntimeError) as e:
            if not _aborted(e):
                raise
            self.stop()
            self.cancelled = True
            FreeCAD.Console.PrintWarning(
                f"UrbanWB: {self.text} cancelled at {100 * done // max(1, total)} %; "
                "the buildings finished are kept\n"
            )
            self._start(f"{self.text}: keeping the buildings finished", total)
            self.shown = 0
            return False
        if done >= total:
            self.stop()
            self.finished = True
        elif time.monotonic() - self.events_at >= EVENTS_S:
            FreeCADGui.updateGui()  # the sequencer's filter passes only paints and Esc
            self.events_at = time.monotonic()
            self._reclaim()
        return not self.cancelled

    def _guard(self, value):  # noqa: ARG002 - the widget's valueChanged(int)
        """The widget changed: if someone else set it (see _reclaim), put it back at once,
        before it is painted or read, so the bar never jumps back."""
        if self.bar is not None:
            self._reclaim()

    def _reclaim(self):
        """Put the status bar's widget back on this run. The sequencer shares it: FreeCAD
        0.20's Start page, a web view, sets it to 0..100 when it (re)loads, even during an
        import, and hides it when loaded, so the bar would read 0 %, then vanish. The value
        is only raised, never below what the bar has shown: the sequencer's count and the
        run's differ by one, and in CI the bar fell by one now and then on both FreeCADs."""
        widget = self.guarded or _status_bar_widget()  # not looked up on every change
        if widget is None:
            return
        want = max(min(self.shown, self.total), self.last_value)
        if widget.maximum() != max(1, self.total):  # another's run on the shared widget
            widget.setRange(0, max(1, self.total))
        if widget.value() < want:
            widget.setValue(want)
        self.last_value = max(self.last_value, widget.value())
        if not widget.isVisible() and time.monotonic() - self.started_at >= SHOW_AFTER_S:
            widget.show()

    def stop(self):
        if self.guarded is not None:
            try:
                self.guarded.valueChanged.disconnect(self._guard)
            except (RuntimeError, TypeError):  # the widget is gone with its window
                pass
            self.guarded = None
        if self.esc is not None:
            QtGui.QApplication.instance().removeEventFilter(self.esc)
            self.esc = None
        if self.bar is not None:
            self.bar.stop()
            self.bar = None

    def __del__(self):  # a run that ended in an exception leaves no bar running
        try:
            self.stop()
        except Exception:  # noqa: BLE001 - the interpreter may be shutting down
            pass


def bar(text):
    return ProgressBar(text)
