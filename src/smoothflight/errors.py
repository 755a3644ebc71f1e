"""The project's own error types: every refusal a user can meet is one of these."""


class SmoothflightError(Exception):
    """Base of every error the command line reports as one line with exit code 2."""


class RuleError(SmoothflightError):
    """An input that breaks a rule, reported as ``source: item: rule`` (item left out when the
    whole source is at fault). Each layer's input errors are subclasses of this one. An item that
    holds a line break or another unprintable character (a key read from the user's file) is
    shown as its repr, so the message stays one line."""

    def __init__(self, source: str, rule: str, item: str | None = None) -> None:
        self.source = source
        self.item = item
        self.rule = rule
        shown = item if item is None or item.isprintable() else repr(item)
        where = f"{source}: {shown}: " if item else f"{source}: "
        super().__init__(where + rule)


class MissionError(RuleError):
    """A mission file or mission that breaks a rule; the message names the file, item and rule."""


class UsageError(SmoothflightError):
    """A command-line value a command cannot use; the message names the option and the rule."""


class OutputError(SmoothflightError):
    """An output file that cannot be written; the message names the file and the reason."""

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"{path}: {reason}")


class UnknownNameError(SmoothflightError):
    """A name (an example mission, a configuration, a suite) that is not one of the known ones; the
    message names the kind of thing and lists the known names. The command line prefixes the option."""

    def __init__(self, kind: str, name: str, known: tuple[str, ...] | list[str]) -> None:
        self.kind = kind
        self.name = name
        self.known = tuple(known)
        super().__init__(f"unknown {kind} {name!r} (choose one of {', '.join(self.known)})")
