"""The exceptions of gtt.

A script's problems are a :class:`ScriptError` (a :class:`ValueError`), each
located as the command line locates it: file, line, column, the dotted field
path and what is allowed. A flight that fails once started is a
:class:`FlightError` carrying the :class:`~gtt.Run` of what was flown; one
stopped by Ctrl-C is an :class:`Interrupted`, a :class:`KeyboardInterrupt`
that also carries it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    from gtt import Run


class ScriptIssue(NamedTuple):
    """One problem of a script, where it is."""

    file: str
    #: 1-based line in ``file``; ``None`` for a field only ``with_`` set.
    line: int | None
    #: 1-based column (characters); ``None`` with ``line``.
    column: int | None
    #: The dotted field path (``"guidance.g1"``), ``""`` for the whole file.
    field: str
    #: What is wrong and what is allowed.
    message: str

    def __str__(self) -> str:
        where = self.file if self.line is None else f"{self.file}:{self.line}:{self.column}"
        field = f"field `{self.field}`: " if self.field else ""
        return f"{where}: {field}{self.message}"


class ScriptError(ValueError):
    """A script (or a field set by ``with_``) that ``gtt fly`` would refuse.

    ``issues`` holds every problem found; ``file``, ``line``, ``column``,
    ``field`` and ``message`` are the first one's.
    """

    def __init__(self, issues: list[tuple[str, int | None, int | None, str, str]]) -> None:
        self.issues = [ScriptIssue(*i) for i in issues]
        first = self.issues[0]
        self.file, self.line, self.column = first.file, first.line, first.column
        self.field, self.message = first.field, first.message
        super().__init__("\n".join(str(i) for i in self.issues))


class FlightError(RuntimeError):
    """A flight that failed once started (``gtt fly``'s exit code 1).

    ``run`` is what was flown up to the failure (its log and summary kept),
    or ``None`` if it failed before the first step.
    """

    def __init__(self, message: str, run: Run | None = None) -> None:
        super().__init__(message)
        self.run = run


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) stopped a flight: ``run`` holds what was flown.

    A :class:`KeyboardInterrupt`, so a loop of flights stops as Python code
    would; catch it to keep the partial run.
    """

    def __init__(self, message: str, run: Run) -> None:
        super().__init__(message)
        self.run = run


# Shown as gtt.ScriptError (not gtt._errors.ScriptError) in tracebacks.
for _cls in (ScriptIssue, ScriptError, FlightError, Interrupted):
    _cls.__module__ = "gtt"
