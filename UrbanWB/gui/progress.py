"""FreeCAD's own progress bar (status bar, Esc cancels) as an api `progress` callback."""

import FreeCAD


class ProgressBar:
    """progress(done, total) -> False once the user cancelled; the run keeps what is built."""

    def __init__(self, text):
        self.text = text
        self.bar = None
        self.shown = 0

    def __call__(self, done, total):
        if self.bar is None:
            self.bar = FreeCAD.Base.ProgressIndicator()
            self.bar.start(self.text, max(1, total))
        try:
            while self.shown < done:
                self.shown += 1
                self.bar.next(True)
        except FreeCAD.Base.FreeCADAbort:
            self.stop()
            FreeCAD.Console.PrintWarning(
                f"UrbanWB: {self.text} cancelled after {done} of "
                f"{total}; the finished ones are kept\n"
            )
            return False
        if done >= total:
            self.stop()
        return True

    def stop(self):
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def bar(text):
    return ProgressBar(text)
