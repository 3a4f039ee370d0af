"""The exceptions and warnings of the itao package."""


class ITAOError(RuntimeError):
    """The computation failed; the message is the ITAO filter's error message."""


class ComputeError(ITAOError):
    """The core refused the input or could not run (a backend unavailable, Custom
    importance without weights, bad weights, out of memory...)."""


class Aborted(ITAOError):
    """The progress callback returned False: the run stopped within one view."""


class ITAOWarning(UserWarning):
    """What the ITAO filter reports as a warning (an option clamped to its range,
    cells skipped, nothing visible)."""
